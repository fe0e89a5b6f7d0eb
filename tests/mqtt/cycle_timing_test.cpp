// A broker that accepts the TCP connection and never answers, and one that
// refuses it: the cell's cycle does not change (issue #16). The same carcass
// on the same simulated plant, three times: without MQTT, against a silent
// listener, against a closed port. Its phases and cycle time in simulated
// time are identical, the journal's writer (which feeds the outbox) drops
// nothing, and the control cycle's compute time per period (its jitter) is
// that of the run without MQTT. The records wait in the outbox.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "app/mqtt/mqtt_session.hpp"
#include "app/simulation/sim_cell.hpp"
#include "broker_rig.hpp"
#include "config/loader.hpp"

using namespace ovicut;
using namespace std::chrono_literals;

namespace {

struct Timing {
  std::vector<app::CarcassResult> carcasses;
  double p50_us = 0, p99_us = 0, max_us = 0;
  std::uint64_t journal_dropped = 0;
  std::size_t outbox_pending = 0;
  std::uint64_t connects = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

Timing run_one(const config::CellConfig& cfg, const std::string& name) {
  const std::string dir = test::make_temp_dir(name);
  simulation::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.out_dir = dir;
  o.journal = dir + "/ovicut.journal";
  simulation::SimCell sim(cfg, o);
  sim.measure_steps = true;
  const auto r = sim.run();
  Timing t;
  t.carcasses = r.carcasses;
  t.p50_us = quantile(r.step_compute_us, 0.5);
  t.p99_us = quantile(r.step_compute_us, 0.99);
  t.max_us = quantile(r.step_compute_us, 1.0);
  sim.journal()->close();  // the last records reach the outbox
  t.journal_dropped = sim.journal()->dropped();
  if (sim.mqtt() != nullptr) {
    t.outbox_pending = sim.mqtt()->outbox().pending();
    t.connects = sim.mqtt()->publisher().stats().connects;
    sim.mqtt()->stop(0ms);  // no broker to wait for
  }
  return t;
}

config::CellConfig with_broker(int port) {
  auto cfg = config::load_embedded_sim();
  cfg.mqtt.broker = "127.0.0.1:" + std::to_string(port);
  cfg.mqtt.site = "plant1";
  cfg.mqtt.area = "lamb";
  cfg.mqtt.line = "line2";
  cfg.mqtt.cell = "cell3";
  cfg.mqtt.client_id = "ovicut-timing";
  cfg.mqtt.keepalive_s = 5;
  return cfg;
}

void expect_same_cycle(const Timing& base, const Timing& t, const char* what) {
  ASSERT_EQ(t.carcasses.size(), base.carcasses.size()) << what;
  for (std::size_t i = 0; i < t.carcasses.size(); ++i) {
    EXPECT_EQ(t.carcasses[i].completed, base.carcasses[i].completed) << what;
    EXPECT_EQ(t.carcasses[i].cuts_done, base.carcasses[i].cuts_done) << what;
    EXPECT_DOUBLE_EQ(t.carcasses[i].cycle_time_s, base.carcasses[i].cycle_time_s) << what << ": cycle time";
  }
  EXPECT_EQ(t.journal_dropped, 0u) << what << ": the journal's writer was held up";
  // The control cycle's compute time per period: the same distribution
  // (bounds wide enough for a shared, loaded machine; a cycle that waited
  // for the broker would take the keepalive, seconds).
  EXPECT_LE(t.p50_us, base.p50_us * 2 + 20) << what;
  EXPECT_LE(t.p99_us, base.p99_us * 2 + 100) << what;
  EXPECT_LE(t.max_us, std::max(base.max_us * 4, 20000.0)) << what;
  EXPECT_EQ(t.connects, 0u) << what << ": nothing to connect to";
  EXPECT_GE(t.outbox_pending, 1u) << what << ": the cycle record waits in the outbox";
  std::printf("%s: step compute p50 %.1f us, p99 %.1f us, max %.1f us (without MQTT %.1f / %.1f / %.1f)\n", what,
              t.p50_us, t.p99_us, t.max_us, base.p50_us, base.p99_us, base.max_us);
}

}  // namespace

TEST(MqttCycleTiming, SilentAndRefusingBrokersLeaveTheCycleUnchanged) {
  const Timing base = run_one(config::load_embedded_sim(), "timing-base");
  ASSERT_EQ(base.carcasses.size(), 1u);
  ASSERT_TRUE(base.carcasses[0].completed);
  {
    test::SilentBroker silent;
    const Timing t = run_one(with_broker(silent.port()), "timing-silent");
    expect_same_cycle(base, t, "silent broker");
  }
  const int closed = test::free_loopback_port();  // nothing listens there
  const Timing t = run_one(with_broker(closed), "timing-refused");
  expect_same_cycle(base, t, "refusing broker");
}
