// The allocation counter of tests/cell_sim with the MQTT publisher on, the
// journal feeding the outbox and a real broker taking the records: still no
// heap allocation on the control cycle's thread (the journal's writer and
// the publisher's thread allocate, off it). Over MQTT 5.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "alloc_counter.hpp"
#include "app/mqtt/mqtt_session.hpp"
#include "app/simulation/sim_cell.hpp"
#include "broker_rig.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {
void arm() { test::AllocCounter::arm_this_thread(); }
void disarm() { test::AllocCounter::disarm_this_thread(); }
}  // namespace

TEST(MqttCycleAllocation, NoneOnTheCycleWithThePublisherOn) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  if (test::mosquitto_binary().empty()) {
    if (test::in_ci()) FAIL() << "mosquitto is not installed (scripts/setup.sh test installs it)";
    GTEST_SKIP() << "mosquitto is not installed";
  }
  const int port = test::free_loopback_port();
  test::Broker broker(test::make_temp_dir("alloc-broker"), port);
  ASSERT_TRUE(broker.start());
  auto cfg = config::load_embedded_sim();
  cfg.mqtt.broker = "127.0.0.1:" + std::to_string(port);
  cfg.mqtt.site = "plant1";
  cfg.mqtt.area = "lamb";
  cfg.mqtt.line = "line2";
  cfg.mqtt.cell = "cell3";
  cfg.mqtt.client_id = "ovicut-alloc";
  cfg.mqtt.protocol = 5;  // MQTT 5 here, 3.1.1 in the broker tests
  const std::string dir = test::make_temp_dir("alloc");
  simulation::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.out_dir = dir;
  o.journal = dir + "/ovicut.journal";
  o.before_cycle = arm;
  o.after_cycle = disarm;
  simulation::SimCell sim(cfg, o);
  ASSERT_NE(sim.mqtt(), nullptr);
  test::AllocCounter::reset();
  const auto r = sim.run();
  ASSERT_EQ(r.carcasses.size(), 1u) << r.end_state;
  EXPECT_TRUE(r.carcasses[0].completed);
  EXPECT_EQ(test::AllocCounter::allocations(), 0u)
      << test::AllocCounter::bytes() << " bytes over " << r.steps << " cycles";
  // The publisher was really at work beside the cycle.
  sim.journal()->close();
  for (int i = 0; i < 200 && sim.mqtt()->outbox().pending() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_GE(sim.mqtt()->publisher().stats().connects, 1u);
  EXPECT_GE(sim.mqtt()->publisher().stats().published, 1u) << "the cycle record reached the broker";
}
