// `ovicut sim` against Debian's mosquitto on 127.0.0.1 (issue #16), checked
// by an independent subscriber: the cycle records match the report and the
// journal, status and counters are retained, a fault run's alarms arrive,
// nothing is lost across a broker restart or a SIGKILLed controller.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "broker_rig.hpp"
#include "sanitizer_scale.hpp"

using namespace ovicut::test;
using namespace std::chrono_literals;

namespace {
const std::string kPrefix = "plant1/lamb/line2/cell3/";
// The issue's three carcasses in the Release build; under the sanitizers
// (3-10x slower, the same code paths) fewer, for CI's time budget.
const int kCarcasses = ovicut::test::cases(3, 3);
const int kRestartCarcasses = ovicut::test::kSanitized ? 2 : 3;  // at least one after the outage

#define REQUIRE_MOSQUITTO()                                                                    \
  do {                                                                                         \
    if (mosquitto_binary().empty()) {                                                          \
      if (in_ci()) FAIL() << "mosquitto is not installed (scripts/setup.sh test installs it)"; \
      GTEST_SKIP() << "mosquitto is not installed (scripts/setup.sh test)";                    \
    }                                                                                          \
  } while (0)

struct SimRun {
  std::string dir, out, config, report;
};

SimRun make_run(const std::string& name, int port, const std::string& extra = "") {
  SimRun r;
  r.dir = make_temp_dir(name);
  r.out = r.dir + "/out";
  r.config = r.dir + "/cell.toml";
  r.report = r.dir + "/report.json";
  std::ofstream(r.config) << sim_config_with_mqtt(port, extra);
  return r;
}

std::vector<std::string> sim_args(const SimRun& r, int carcasses, const std::string& fault = "") {
  std::vector<std::string> a = {OVICUT_BINARY, "sim", "--config", r.config, "--carcasses", std::to_string(carcasses),
                                "--out",       r.out, "--report", r.report};
  if (!fault.empty()) {
    a.push_back("--fault");
    a.push_back(fault);
  }
  return a;
}

// The outbox's messages as a supervisor keeps them: the first of each seq
// (a duplicate carries the same seq), in arrival order.
std::vector<nlohmann::json> first_of_each_seq(const std::vector<Message>& all) {
  std::vector<nlohmann::json> out;
  std::set<std::uint64_t> seen;
  for (const auto& m : all) {
    if (m.topic != kPrefix + "cycles" && m.topic != kPrefix + "alarms") continue;
    auto j = m.json();
    if (!j.is_object() || !j.contains("seq")) continue;
    j["topic"] = m.topic;
    if (seen.insert(j["seq"].get<std::uint64_t>()).second) out.push_back(j);
  }
  return out;
}

// In order and none missing: seq 1, 2, 3, ... as they first arrive.
void expect_in_order_none_missing(const std::vector<nlohmann::json>& msgs) {
  for (std::size_t i = 0; i < msgs.size(); ++i)
    EXPECT_EQ(msgs[i]["seq"].get<std::uint64_t>(), i + 1) << "message " << i << ": " << msgs[i].dump();
}

std::vector<nlohmann::json> cycles_of(const std::vector<nlohmann::json>& msgs) {
  std::vector<nlohmann::json> out;
  for (const auto& m : msgs)
    if (m["topic"] == kPrefix + "cycles") out.push_back(m);
  return out;
}

std::size_t count_lines_with(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find(what) != std::string::npos) ++n;
  return n;
}

}  // namespace

TEST(MqttSim, ThreeCarcassesGiveThreeCycleRecordsMatchingReportAndJournal) {
  REQUIRE_MOSQUITTO();
  const int port = free_loopback_port();
  SimRun r = make_run("three", port);
  Broker broker(make_temp_dir("three-broker"), port);
  ASSERT_TRUE(broker.start());
  Subscriber sup(port, "supervisor-three", kPrefix + "#", true);
  ASSERT_TRUE(sup.start());
  ASSERT_TRUE(sup.wait_for([](const std::vector<Message>&) { return true; }, 200ms));
  std::this_thread::sleep_for(200ms);  // subscribed
  Child sim;
  ASSERT_TRUE(sim.start(sim_args(r, kCarcasses), r.dir + "/sim.log"));
  ASSERT_EQ(sim.wait(180s), 0) << slurp(r.dir + "/sim.log");
  ASSERT_TRUE(sup.wait_for(
      [](const std::vector<Message>& m) { return cycles_of(first_of_each_seq(m)).size() >= std::size_t(kCarcasses); },
      10s));

  const auto msgs = first_of_each_seq(sup.messages());
  expect_in_order_none_missing(msgs);
  const auto cycles = cycles_of(msgs);
  const auto report = nlohmann::json::parse(slurp(r.report));
  ASSERT_EQ(cycles.size(), std::size_t(kCarcasses));
  ASSERT_EQ(report["carcasses"].size(), std::size_t(kCarcasses));
  for (std::size_t i = 0; i < std::size_t(kCarcasses); ++i) {
    const auto& c = cycles[i];
    const auto& rep = report["carcasses"][i];
    EXPECT_EQ(c["carcass_id"], rep["id"]) << c.dump();
    EXPECT_EQ(c["result"], rep["result"]);
    EXPECT_EQ(c["cuts_done"], rep["cuts_done"]);
    EXPECT_NEAR(c["cycle_time_s"].get<double>(), rep["cycle_time_s"].get<double>(), 1e-6);
    EXPECT_EQ(c["cuts"].size(), 7u);
    EXPECT_TRUE(c["plan"]["accepted"].get<bool>());
    // Hung by the hind legs: hind legs above the forelegs above the neck.
    EXPECT_GT(c["landmarks"]["z_hindleg_mm"].get<double>(), c["landmarks"]["z_foreleg_mm"].get<double>());
    EXPECT_GT(c["landmarks"]["z_foreleg_mm"].get<double>(), c["landmarks"]["z_neck_mm"].get<double>());
    EXPECT_FALSE(c["calibration_date"].get<std::string>().empty());
    double phases = 0;
    for (const auto& [name, s] : c["phase_times_s"].items()) phases += s.get<double>();
    EXPECT_NEAR(phases, c["cycle_time_s"].get<double>(), 1e-6) << "the phase times add up to the cycle";
  }
  // The journal has the same three carcass ends.
  const std::string journal = slurp(r.out + "/ovicut.journal");
  EXPECT_EQ(count_lines_with(journal, "type=carcass_end"), std::size_t(kCarcasses));
  for (const auto& c : cycles)
    EXPECT_NE(journal.find("carcass=" + std::to_string(c["carcass_id"].get<int>()) + " type=carcass_end"),
              std::string::npos);

  // Live status: published on change.
  const auto status = sup.on(kPrefix + "status");
  ASSERT_GE(status.size(), 3u);
  bool saw_phase = false;
  for (const auto& s : status) saw_phase = saw_phase || !s.json()["phase"].get<std::string>().empty();
  EXPECT_TRUE(saw_phase);
  // "time" is the publisher's clock: consecutive status messages are >= 100 ms
  // apart (the last, at the stop, may follow sooner).
  auto ms_of = [](const Message& m) {
    const std::string t = m.json()["time"].get<std::string>();  // ...THH:MM:SS.mmmZ
    return ((std::stoi(t.substr(11, 2)) * 60 + std::stoi(t.substr(14, 2))) * 60 + std::stoi(t.substr(17, 2))) * 1000 +
           std::stoi(t.substr(20, 3));
  };
  for (std::size_t i = 1; i + 1 < status.size(); ++i)
    EXPECT_GE(ms_of(status[i]) - ms_of(status[i - 1]), 99) << "status " << i << " came too soon";

  // A supervisor that comes later gets the retained status, counters and online.
  Subscriber late(port, "supervisor-late", kPrefix + "#", true);
  ASSERT_TRUE(late.start());
  ASSERT_TRUE(late.wait_for(
      [](const std::vector<Message>& m) {
        int n = 0;
        for (const auto& x : m)
          n += x.retained && (x.topic == kPrefix + "status" || x.topic == kPrefix + "counters" ||
                              x.topic == kPrefix + "online" || x.topic == kPrefix + "birth");
        return n >= 4;
      },
      5s));
  for (const auto& m : late.messages()) {
    EXPECT_TRUE(m.retained) << m.topic << " is not retained";
    const auto j = m.json();
    if (m.topic == kPrefix + "counters") {
      EXPECT_EQ(j["ProdProcessedCount"], kCarcasses);
      EXPECT_EQ(j["ProdDefectiveCount"], 0);
      EXPECT_EQ(j["completed"], kCarcasses);
      EXPECT_GT(j["carcasses_per_hour"].get<double>(), 0);
    } else if (m.topic == kPrefix + "status") {
      EXPECT_EQ(j["state"], report["end_state"]);
      EXPECT_TRUE(j["health"]["valve_terminal"].get<bool>());
    } else if (m.topic == kPrefix + "online") {
      EXPECT_FALSE(j["online"].get<bool>()) << "an orderly stop says offline";
    } else if (m.topic == kPrefix + "cycles" || m.topic == kPrefix + "alarms") {
      ADD_FAILURE() << "cycle records and alarms are not retained: " << m.topic;
    }
  }
}

TEST(MqttSim, FaultRunPublishesItsAlarms) {
  REQUIRE_MOSQUITTO();
  const int port = free_loopback_port();
  SimRun r = make_run("fault", port);
  Broker broker(make_temp_dir("fault-broker"), port);
  ASSERT_TRUE(broker.start());
  Subscriber sup(port, "supervisor-fault", kPrefix + "#", true);
  ASSERT_TRUE(sup.start());
  std::this_thread::sleep_for(200ms);
  Child sim;
  ASSERT_TRUE(sim.start(sim_args(r, 1, "supply_loss"), r.dir + "/sim.log"));
  ASSERT_GE(sim.wait(120s), 0) << slurp(r.dir + "/sim.log");
  const auto report = nlohmann::json::parse(slurp(r.report));
  std::set<std::string> reported;
  for (const auto& c : report["carcasses"])
    for (const auto& a : c["alarms"]) reported.insert(a.get<std::string>());
  ASSERT_FALSE(reported.empty()) << "the fault raised no alarm: " << slurp(r.dir + "/sim.log");
  ASSERT_TRUE(sup.wait_for(
      [&](const std::vector<Message>& m) {
        std::set<std::string> raised;
        for (const auto& j : first_of_each_seq(m))
          if (j["topic"] == kPrefix + "alarms" && j["event"] == "raised") raised.insert(j["code"].get<std::string>());
        for (const auto& code : reported)
          if (raised.count(code) == 0) return false;
        return true;
      },
      10s))
      << "reported alarms not all on the broker";
  const auto msgs = first_of_each_seq(sup.messages());
  expect_in_order_none_missing(msgs);
  for (const auto& j : msgs) {
    if (j["topic"] != kPrefix + "alarms") continue;
    EXPECT_FALSE(j["text"].get<std::string>().empty());
    EXPECT_FALSE(j["time"].get<std::string>().empty());
    EXPECT_TRUE(j.contains("carcass_id"));
  }
  // The carcass's record says how it ended.
  const auto cycles = cycles_of(msgs);
  ASSERT_EQ(cycles.size(), report["carcasses"].size());
  EXPECT_EQ(cycles[0]["result"], report["carcasses"][0]["result"]);
}

TEST(MqttSim, BrokerKilledMidRunAndRestartedNothingLostInOrder) {
  REQUIRE_MOSQUITTO();
  const int port = free_loopback_port();
  SimRun r = make_run("restart", port);
  Broker broker(make_temp_dir("restart-broker"), port);
  ASSERT_TRUE(broker.start());
  // A persistent session: the broker keeps what arrives while this client
  // reconnects, and its persistence keeps the session across the restart.
  Subscriber sup(port, "supervisor-restart", kPrefix + "#", false);
  ASSERT_TRUE(sup.start());
  std::this_thread::sleep_for(200ms);
  Child sim;
  ASSERT_TRUE(sim.start(sim_args(r, kRestartCarcasses), r.dir + "/sim.log"));
  ASSERT_TRUE(
      sup.wait_for([](const std::vector<Message>& m) { return !cycles_of(first_of_each_seq(m)).empty(); }, 120s))
      << slurp(r.dir + "/sim.log");
  const std::size_t before = cycles_of(first_of_each_seq(sup.messages())).size();
  broker.stop();
  std::this_thread::sleep_for(1500ms);  // the cell runs on; its records wait in the outbox
  ASSERT_TRUE(sim.running()) << "the run ended during the outage: not mid-run";
  ASSERT_TRUE(broker.start());
  ASSERT_EQ(sim.wait(180s), 0) << slurp(r.dir + "/sim.log");
  ASSERT_TRUE(sup.wait_for(
      [](const std::vector<Message>& m) {
        return cycles_of(first_of_each_seq(m)).size() >= std::size_t(kRestartCarcasses);
      },
      20s))
      << "cycle records after the restart: " << cycles_of(first_of_each_seq(sup.messages())).size();
  const auto msgs = first_of_each_seq(sup.messages());
  expect_in_order_none_missing(msgs);
  const auto cycles = cycles_of(msgs);
  ASSERT_EQ(cycles.size(), std::size_t(kRestartCarcasses));
  EXPECT_LT(before, std::size_t(kRestartCarcasses)) << "records were still to come when the broker went";
  const auto report = nlohmann::json::parse(slurp(r.report));
  for (std::size_t i = 0; i < std::size_t(kRestartCarcasses); ++i)
    EXPECT_EQ(cycles[i]["carcass_id"], report["carcasses"][i]["id"]);
}

TEST(MqttSim, ControllerSigkilledWithRecordsInTheOutboxDeliversThemAfterRestart) {
  REQUIRE_MOSQUITTO();
  const int port = free_loopback_port();  // nothing listens yet: the records stay in the outbox
  SimRun r = make_run("sigkill", port);
  const std::string outbox = r.out + "/ovicut.journal.mqtt-outbox";
  Child sim;
  ASSERT_TRUE(sim.start(sim_args(r, 3), r.dir + "/sim1.log"));
  const auto until = std::chrono::steady_clock::now() + 120s;
  while (count_lines_with(slurp(outbox), kPrefix + "cycles ") < 1 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(20ms);
  sim.kill9();
  const std::string left = slurp(outbox);
  const std::size_t cycles_left = count_lines_with(left, kPrefix + "cycles ");
  ASSERT_GE(cycles_left, 1u) << slurp(r.dir + "/sim1.log");

  Broker broker(make_temp_dir("sigkill-broker"), port);
  ASSERT_TRUE(broker.start());
  Subscriber sup(port, "supervisor-sigkill", kPrefix + "#", true);
  ASSERT_TRUE(sup.start());
  std::this_thread::sleep_for(200ms);
  Child again;
  ASSERT_TRUE(again.start(sim_args(r, 1), r.dir + "/sim2.log"));
  ASSERT_GE(again.wait(180s), 0) << slurp(r.dir + "/sim2.log");
  ASSERT_TRUE(sup.wait_for(
      [&](const std::vector<Message>& m) { return cycles_of(first_of_each_seq(m)).size() >= cycles_left + 1; }, 20s))
      << slurp(r.dir + "/sim2.log");
  const auto msgs = first_of_each_seq(sup.messages());
  expect_in_order_none_missing(msgs);
  // The records the killed controller left come first, as they were written.
  const auto cycles = cycles_of(msgs);
  std::istringstream in(left);
  std::size_t k = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find(kPrefix + "cycles ") == std::string::npos) continue;
    const auto j = nlohmann::json::parse(line.substr(line.find('{')));
    ASSERT_LT(k, cycles.size());
    EXPECT_EQ(cycles[k]["seq"], j["seq"]);
    EXPECT_EQ(cycles[k]["carcass_id"], j["carcass_id"]);
    ++k;
  }
  EXPECT_GT(cycles.back()["seq"].get<std::uint64_t>(), cycles[k - 1]["seq"].get<std::uint64_t>())
      << "the restarted controller's own record follows";
}
