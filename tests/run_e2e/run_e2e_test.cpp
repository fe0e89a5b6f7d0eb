// `ovicut run` end to end: the controller as a child process, on the cell's
// real transports (Modbus TCP to the valve terminal, the robot links over
// UDP, the scanner link over TCP), against the simulated plant of
// run_plant.hpp on loopback, commanded with `ovicut ctl` and read back
// through its status file and journal. The plant's interlock monitor sees
// every move and every coil.
#include <gtest/gtest.h>

#include <cstring>

#include "app/journal/journal_reader.hpp"
#include "broker_rig.hpp"
#include "run_plant.hpp"
#include "run_rig.hpp"

using namespace ovicut;
using namespace std::chrono_literals;

namespace {

class RunE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("ovicut-run-e2e-" + std::to_string(getpid()) + "-" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    sim_cfg_ = test::with_loaded_runner_timing(config::load_embedded_sim());
  }
  void TearDown() override {
    run_.reset();
    if (plant_) plant_->stop();
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  // The plant, the configuration naming its ports, and calib.json.
  void start(double calibration_age_days = 1.0) {
    plant_ = std::make_unique<test::RunPlant>(sim_cfg_, 4.0, 11);
    plant_->start();
    const test::RunRigPorts ports{plant_->valve_terminal_port(), plant_->scan_link_port(), plant_->cut_link_port(),
                                  plant_->scanner_port()};
    config_ = (dir_ / "cell.toml").string();
    std::ofstream(config_) << test::run_config_text(dir_.string(), ports) << extra_config_;
    cfg_ = config::load_file(config_);  // the program loads the same file
    test::write_true_calibration(cfg_, cfg_.calibration.file, calibration_age_days);
    run_ = std::make_unique<test::RunProcess>(config_, log("run"));
    ASSERT_TRUE(test::wait_for([&] { return ctl("status") == 0; }, 10s)) << test::file_text(log("run"));
  }
  int ctl(const std::string& command) { return test::ovicut_exit({"ctl", "--config", config_, command}, log("ctl")); }
  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  std::optional<app::StatusSnapshot> status() const { return test::read_status(cfg_.paths.status); }
  bool in_state(const char* state) const {
    auto s = status();
    return s && std::strcmp(s->state, state) == 0;
  }
  void reset_and_start() {
    ASSERT_EQ(ctl("Reset"), 0) << test::file_text(log("ctl"));
    ASSERT_TRUE(test::wait_for([&] { return in_state("Idle"); }, 30s)) << "never Idle: " << test::file_text(log("run"));
    ASSERT_EQ(ctl("Start"), 0) << test::file_text(log("ctl"));
  }

  std::filesystem::path dir_;
  std::string extra_config_;  // appended to the configuration (a section the shipped file lacks)
  config::CellConfig sim_cfg_, cfg_;
  std::string config_;
  std::unique_ptr<test::RunPlant> plant_;
  std::unique_ptr<test::RunProcess> run_;
};

TEST_F(RunE2E, OneCarcassThroughTheRealTransports) {
  ASSERT_NO_FATAL_FAILURE(start());
  ASSERT_NO_FATAL_FAILURE(reset_and_start());
  const bool done = test::wait_for(
      [&] {
        auto s = status();
        return s && (s->carcasses_completed >= 1 || s->carcasses_aborted >= 1);
      },
      240s);
  ASSERT_TRUE(done) << test::file_text(log("run"));
  const auto s = *status();
  EXPECT_EQ(s.carcasses_completed, 1u) << test::file_text(log("run"));
  EXPECT_EQ(s.carcasses_aborted, 0u);
  EXPECT_EQ(s.cuts_done, 7u);
  // The carcass is released, and the line stopped with SIGTERM: exit 0.
  ASSERT_TRUE(test::wait_for([&] { return plant_->snapshot().carcasses_released == 1; }, 10s));
  const auto code = run_->signal_and_wait(SIGTERM, 10s);
  ASSERT_TRUE(code.has_value()) << "ovicut run did not stop on SIGTERM";
  EXPECT_EQ(*code, 0) << test::file_text(log("run"));
  EXPECT_NE(test::file_text(log("run")).find("ovicut run: stopped"), std::string::npos);

  const auto p = plant_->snapshot();
  EXPECT_EQ(p.violations, 0u) << (p.messages.empty() ? "" : p.messages.front());
  EXPECT_GE(p.cutter_starts, 7);  // on for each cut's path (a cut in two parts runs twice)
  EXPECT_GE(p.scans_served, cfg_.scan.poses.size());
  // The journal knows the carcass ended; a restart would count on from it.
  auto j = app::read_journal(cfg_.paths.journal);
  ASSERT_TRUE(j.has_value()) << j.error().what;
  EXPECT_FALSE(j->carcass_in_cell);
  EXPECT_TRUE(j->last_cycle_ended);
  EXPECT_EQ(j->last_carcass_id, 1u);
  EXPECT_EQ(j->skipped, 0u);
  // The plan files of carcass 1.
  for (const char* ext : {".plan.json", ".plan.svg", ".plan.mod"})
    EXPECT_TRUE(std::filesystem::exists(cfg_.paths.output_dir + "/carcass-1" + ext)) << ext;
}

// `ovicut run` publishes to the plant's broker (docs/mqtt.md): Debian's
// mosquitto on 127.0.0.1, an independent subscriber sees the retained status
// and online flag, the carcass's cycle record and the counters; an orderly
// stop leaves online = false, retained.
TEST_F(RunE2E, OneCarcassOnThePlantsBroker) {
  if (test::mosquitto_binary().empty()) {
    if (test::in_ci()) FAIL() << "mosquitto is not installed (scripts/setup.sh test installs it)";
    GTEST_SKIP() << "mosquitto is not installed (scripts/setup.sh test)";
  }
  const int port = test::free_loopback_port();
  test::Broker broker(test::make_temp_dir("run-e2e-broker"), port);
  ASSERT_TRUE(broker.start());
  const std::string prefix = "plant1/lamb/line2/cell3/";
  test::Subscriber sup(port, "supervisor-run-e2e", prefix + "#", true);
  ASSERT_TRUE(sup.start());
  extra_config_ = "\n[mqtt]\nbroker = \"127.0.0.1:" + std::to_string(port) +
                  "\"\nsite = \"plant1\"\narea = \"lamb\"\nline = \"line2\"\ncell = \"cell3\"\nkeepalive_s = 5\n";
  ASSERT_NO_FATAL_FAILURE(start());
  ASSERT_NO_FATAL_FAILURE(reset_and_start());
  auto cycle_of_carcass_1 = [&](const std::vector<test::Message>& msgs) {
    for (const auto& m : msgs) {
      if (m.topic != prefix + "cycles") continue;
      const auto j = m.json();
      if (j.is_object() && j.value("carcass_id", 0) == 1) return true;
    }
    return false;
  };
  ASSERT_TRUE(sup.wait_for(cycle_of_carcass_1, 240s)) << test::file_text(log("run"));
  nlohmann::json cycle;
  for (const auto& m : sup.on(prefix + "cycles"))
    if (m.json().value("carcass_id", 0) == 1) cycle = m.json();
  EXPECT_EQ(cycle["result"], "completed") << cycle.dump();
  EXPECT_EQ(cycle["cuts_done"], 7);
  EXPECT_EQ(cycle["cuts"].size(), 7u);
  EXPECT_GE(cycle["seq"].get<int>(), 1);
  EXPECT_FALSE(cycle["calibration_date"].get<std::string>().empty());
  // The status reached the broker, the counters count the carcass.
  EXPECT_FALSE(sup.on(prefix + "status").empty());
  ASSERT_TRUE(sup.wait_for(
      [&](const std::vector<test::Message>&) {
        for (const auto& m : sup.on(prefix + "counters"))
          if (m.json().value("completed", 0) == 1) return true;
        return false;
      },
      10s));
  const auto code = run_->signal_and_wait(SIGTERM, 15s);
  ASSERT_TRUE(code.has_value()) << "ovicut run did not stop on SIGTERM";
  EXPECT_EQ(*code, 0) << test::file_text(log("run"));
  // A supervisor that connects now is told, retained, that the cell is offline.
  test::Subscriber late(port, "supervisor-late", prefix + "online", true);
  ASSERT_TRUE(late.start());
  ASSERT_TRUE(late.wait_for([](const std::vector<test::Message>& m) { return !m.empty(); }, 5s));
  const auto online = late.messages().back();
  EXPECT_TRUE(online.retained);
  EXPECT_FALSE(online.json().value("online", true)) << online.payload;
}

TEST_F(RunE2E, SigtermMidCutStopsRobotsAndCutterAndLeavesTheClamps) {
  ASSERT_NO_FATAL_FAILURE(start());
  ASSERT_NO_FATAL_FAILURE(reset_and_start());
  ASSERT_TRUE(test::wait_for(
      [&] {
        auto p = plant_->snapshot();
        return p.cutter_on && p.cut_moving;
      },
      240s))
      << "never cutting: " << test::file_text(log("run"));
  const auto code = run_->signal_and_wait(SIGTERM, 10s);
  ASSERT_TRUE(code.has_value()) << "ovicut run did not stop on SIGTERM";
  EXPECT_EQ(*code, 0) << test::file_text(log("run"));
  const auto p = plant_->snapshot();
  EXPECT_FALSE(p.cut_moving);
  EXPECT_FALSE(p.scan_moving);
  EXPECT_FALSE(p.cutter_on);
  EXPECT_GT(p.clamp1, 0.99) << "the clamps must stay closed";
  EXPECT_GT(p.clamp2, 0.99);
  EXPECT_EQ(p.violations, 0u) << (p.messages.empty() ? "" : p.messages.front());
  // The stop ends the carcass's cycle as aborted, in the journal before the
  // exit; whoever starts the cell again scans before any cut (I8).
  auto j = app::read_journal(cfg_.paths.journal);
  ASSERT_TRUE(j.has_value()) << j.error().what;
  EXPECT_FALSE(j->carcass_in_cell);
  EXPECT_EQ(j->last_carcass_id, 1u);
  const std::string journal = test::file_text(cfg_.paths.journal);
  EXPECT_NE(journal.find("type=carcass_end state=13:Stopping phase=11:cut_run"), std::string::npos) << journal;
  EXPECT_NE(journal.find("text=\"aborted\""), std::string::npos);
}

TEST_F(RunE2E, ExpiredCalibrationRefusesProduction) {
  ASSERT_NO_FATAL_FAILURE(start(/*calibration_age_days=*/sim_cfg_.calibration.max_age_days + 30.0));
  ASSERT_EQ(ctl("Reset"), 0);
  ASSERT_TRUE(test::wait_for([&] { return in_state("Idle"); }, 30s)) << test::file_text(log("run"));
  (void)ctl("Start");
  ASSERT_TRUE(test::wait_for(
      [&] {
        auto s = status();
        if (!s) return false;
        for (std::uint32_t i = 0; i < s->alarm_count; ++i)
          if (std::strcmp(s->alarms[i], "CALIBRATION_INVALID") == 0) return true;
        return false;
      },
      10s))
      << test::file_text(log("run"));
  std::this_thread::sleep_for(500ms);
  const auto p = plant_->snapshot();
  EXPECT_EQ(p.cutter_starts, 0);
  EXPECT_LT(p.clamp1, 0.01) << "no clamp closes without a valid calibration";
  EXPECT_EQ(p.scans_served, 0u);
  EXPECT_NE(test::file_text(log("run")).find("CALIBRATION_INVALID"), std::string::npos);
  EXPECT_EQ(run_->signal_and_wait(SIGINT, 10s), std::optional<int>(0));
}

}  // namespace
