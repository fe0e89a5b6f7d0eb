// Operator-run calibration (docs/cli.md): `ovicut ctl Calibrate` makes the
// next Start run the calibration mode, every step of it is journaled, the
// calib.json it replaces is kept as calib.json.previous, and
// `ovicut ctl CalibrationRollback` goes back to that one after the same
// validity check (a refused rollback changes nothing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/calibration/calib_json.hpp"
#include "app/calibration/calibration_worker.hpp"
#include "app/control/control_dispatch.hpp"
#include "app/simulation/sim_cell.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {

std::string scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ovicut-rollback-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A valid calibration whose X is the identity moved by (x, 0, 0), dated age_days ago.
app::CalibFile calibration_at(double x, double age_days) {
  app::CalibFile f;
  f.X.t = Vec3(x, 0, 0);
  f.Y.t = Vec3(2700, 0, 0);
  f.samples = f.samples_total = 20;
  f.rms_rot_deg = 0.01;
  f.rms_mm = 0.1;
  f.date = app::format_iso8601_utc(std::chrono::system_clock::now() -
                                   std::chrono::seconds(static_cast<long>(age_days * 86400)));
  return f;
}

double x_of(const std::string& path) {
  auto f = app::read_calib_json(path);
  return f ? f->X.t.x() : -1;
}

void wait_done(app::CalibrationWorker& w) {
  for (int i = 0; i < 500 && w.poll() == app::CalibSolveState::Busy; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

}  // namespace

TEST(CalibrationRollback, SwapsWithThePreviousOnlyWhenItIsValid) {
  const config::CalibrationConfig cfg;  // 30 days, residual limits 0.5 deg / 2 mm
  const std::string dir = scratch("worker");
  const std::string file = dir + "/calib.json", prev = app::previous_calibration_file(file);
  app::CalibrationWorker w(cfg, 64, file);

  // No previous: refused, nothing written.
  ASSERT_TRUE(app::write_calib_json(file, calibration_at(20, 1)));
  ASSERT_TRUE(w.submit_rollback());
  wait_done(w);
  ASSERT_EQ(w.poll(), app::CalibSolveState::Failed);
  EXPECT_EQ(w.failure(), app::CalibFailure::NoPrevious) << w.error();
  EXPECT_FALSE(std::filesystem::exists(prev));
  w.acknowledge();

  // A valid previous: the two change places, the result is the previous one.
  ASSERT_TRUE(app::write_calib_json(prev, calibration_at(10, 2)));
  ASSERT_TRUE(w.submit_rollback());
  EXPECT_FALSE(w.submit_rollback()) << "one job at a time";
  wait_done(w);
  ASSERT_EQ(w.poll(), app::CalibSolveState::Done) << w.error();
  EXPECT_TRUE(w.result().rolled_back);
  EXPECT_DOUBLE_EQ(w.result().X.t.x(), 10);
  EXPECT_NEAR(static_cast<double>(w.result().valid_for_ns) / 86400e9, 28.0, 0.01) << "30 days from its date";
  EXPECT_DOUBLE_EQ(x_of(file), 10);
  EXPECT_DOUBLE_EQ(x_of(prev), 20);
  w.acknowledge();
  // A second rollback undoes the first.
  ASSERT_TRUE(w.submit_rollback());
  wait_done(w);
  ASSERT_EQ(w.poll(), app::CalibSolveState::Done) << w.error();
  EXPECT_DOUBLE_EQ(x_of(file), 20);
  EXPECT_DOUBLE_EQ(x_of(prev), 10);
  w.acknowledge();

  // A previous past its age limit: refused by the validity check, files as they were.
  ASSERT_TRUE(app::write_calib_json(prev, calibration_at(30, 40)));
  ASSERT_TRUE(w.submit_rollback());
  wait_done(w);
  ASSERT_EQ(w.poll(), app::CalibSolveState::Failed);
  EXPECT_EQ(w.failure(), app::CalibFailure::PreviousInvalid);
  EXPECT_NE(std::string(w.error()).find("calib.json.previous"), std::string::npos) << w.error();
  EXPECT_DOUBLE_EQ(x_of(file), 20);
  EXPECT_DOUBLE_EQ(x_of(prev), 30);
}

// The whole path on the simulated cell: Calibrate from the control channel,
// Start, the mode runs and saves (keeping the old file), every step
// journaled; then CalibrationRollback puts the old calibration back in the
// cell and in calib.json.
TEST(CalibrationRollback, OperatorCalibratesThenRollsBackOnTheSimulatedCell) {
  const auto cfg = config::load_embedded_sim();
  const std::string dir = scratch("cell");
  const std::string file = dir + "/calib.json";
  ASSERT_TRUE(app::write_calib_json(file, calibration_at(123, 1)));  // the calibration in use before
  simulation::SimRunOptions o;
  o.carcasses = 0;
  o.calibrate = true;             // the plant: an empty hook, the monitor's calibration rules (C1)
  o.calibrate_on_command = true;  // the cell: only when the operator asks
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.calibration_file = file;
  o.journal = dir + "/ovicut.journal";
  o.external_operator = true;
  std::atomic<bool> stop{false};
  o.stop = &stop;
  enum class Step { Reset, Calibrate, Start, Calibrating, Rollback, RollingBack, Done } step = Step::Reset;
  const char* calibrate_why = "";
  bool calibrate_ok = false, rollback_ok = false, refused_while_running = false;
  double x_after_calibration = 0;
  std::uint64_t steps = 0;
  std::string trace;  // the states seen, for a failure's message
  app::State last = app::State::Stopped;
  o.on_step = [&](simulation::SimCell& s) {
    app::Cell& c = s.cell();
    app::ControlRequest r;
    if (c.state() != last || steps == 0) {
      last = c.state();
      trace += std::string(app::to_string(last)) + " ";
      for (std::size_t k = 0; k < c.alarms().size(); ++k)
        trace += std::string("[") + app::to_string(c.alarms()[k].code) + "] ";
    }
    if (++steps > 2'000'000) stop.store(true);  // bounded: ~2 h of simulated 4 ms cycles
    switch (step) {
      case Step::Reset:
        if (c.state() == app::State::Stopped && c.command(app::Command::Reset)) step = Step::Calibrate;
        break;
      case Step::Calibrate:
        if (c.state() != app::State::Idle) break;
        r.command = app::ControlCommand::Calibrate;
        calibrate_ok = app::apply_control_request(c, nullptr, r, 0, &calibrate_why);
        step = Step::Start;
        break;
      case Step::Start:
        if (c.command(app::Command::Start)) step = Step::Calibrating;
        break;
      case Step::Calibrating:
        if (c.calibrating() && !refused_while_running) {
          r.command = app::ControlCommand::CalibrationRollback;
          refused_while_running = !app::apply_control_request(c, nullptr, r, 0, nullptr);
        }
        if (c.state() == app::State::Complete) {
          x_after_calibration = c.calibration_X().t.x();
          step = Step::Rollback;
        }
        break;
      case Step::Rollback:
        r.command = app::ControlCommand::CalibrationRollback;
        rollback_ok = app::apply_control_request(c, nullptr, r, 0, nullptr);
        step = Step::RollingBack;
        break;
      case Step::RollingBack:
        if (!c.rollback_pending()) {
          step = Step::Done;
          stop.store(true);
        }
        break;
      case Step::Done:
        break;
    }
  };
  simulation::SimCell sim(cfg, o);
  const auto res = sim.run();
  ASSERT_EQ(step, Step::Done) << "ended in " << res.end_state << " at step " << static_cast<int>(step)
                              << "; states: " << trace;
  EXPECT_TRUE(calibrate_ok) << calibrate_why;
  EXPECT_TRUE(refused_while_running) << "no rollback while the mode runs";
  EXPECT_EQ(sim.cell().calibrations_done(), 1u);
  EXPECT_NEAR(x_after_calibration, cfg.sim.true_X.t.x(), 3.0) << "the cell cut with the new calibration";
  EXPECT_NEAR(x_of(app::previous_calibration_file(file)), cfg.sim.true_X.t.x(), 3.0)
      << "after the rollback the new one is the previous";
  EXPECT_TRUE(rollback_ok);
  EXPECT_DOUBLE_EQ(sim.cell().calibration_X().t.x(), 123) << "the cell cuts with the old calibration again";
  EXPECT_TRUE(sim.cell().calibration_usable());
  EXPECT_DOUBLE_EQ(x_of(file), 123);
  EXPECT_EQ(res.interlock_violations, 0u);
  // Every step journaled: started, each pose pair, the save, the rollback.
  const std::string journal = text_of(o.journal);
  EXPECT_NE(journal.find("calibration started"), std::string::npos) << journal.substr(0, 2000);
  EXPECT_NE(journal.find("type=calibration"), std::string::npos);
  EXPECT_NE(journal.find("saved calib.json"), std::string::npos);
  EXPECT_NE(journal.find("rollback requested"), std::string::npos);
  EXPECT_NE(journal.find("rolled back to calib.json.previous"), std::string::npos);
  std::size_t measure = 0;
  for (std::size_t at = journal.find("calib_measure"); at != std::string::npos;
       at = journal.find("calib_measure", at + 1))
    ++measure;
  EXPECT_EQ(measure, cfg.calibration.scan_robot_poses.size()) << "one Measure record per pose pair";
}

// A rollback with nothing to go back to: the cell raises CALIBRATION_INVALID
// (detail: no previous) and keeps cutting with what it has. While the check
// runs, Start is refused (no carcass scanned with one X, Y and cut with the
// other).
TEST(CalibrationRollback, RefusedRollbackRaisesCalibrationInvalidAndChangesNothing) {
  const auto cfg = config::load_embedded_sim();
  const std::string dir = scratch("refused");
  const std::string file = dir + "/calib.json";
  ASSERT_TRUE(app::write_calib_json(file, calibration_at(123, 1)));
  simulation::SimRunOptions o;
  o.carcasses = 0;
  o.calibrate = true;
  o.calibrate_on_command = true;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.calibration_file = file;
  o.external_operator = true;
  std::atomic<bool> stop{false};
  o.stop = &stop;
  bool requested = false, alarm = false, start_refused = false;
  int idle_steps = 0;
  const char* start_why = "";
  double x_before = 0, x_after = 0;
  std::uint64_t steps = 0;
  o.on_step = [&](simulation::SimCell& s) {
    app::Cell& c = s.cell();
    if (++steps > 100'000) stop.store(true);  // bounded
    if (!requested) {
      if (c.state() == app::State::Stopped) c.command(app::Command::Reset);
      if (c.state() != app::State::Idle || ++idle_steps < 250) return;  // 1 s: the E-stop chain read healthy
      x_before = c.calibration_X().t.x();
      app::ControlRequest r;
      r.command = app::ControlCommand::CalibrationRollback;
      requested = app::apply_control_request(c, nullptr, r, 0, nullptr);
      start_refused = c.rollback_pending() && !c.command(app::Command::Start, &start_why);
      return;
    }
    if (c.rollback_pending()) return;
    for (std::size_t k = 0; k < c.alarms().size(); ++k)
      alarm = alarm || (c.alarms()[k].code == app::AlarmCode::CalibrationInvalid &&
                        c.alarms()[k].detail == static_cast<std::int32_t>(app::CalibFailure::NoPrevious));
    x_after = c.calibration_X().t.x();
    stop.store(true);
  };
  simulation::SimCell sim(cfg, o);
  (void)sim.run();
  ASSERT_TRUE(requested);
  EXPECT_TRUE(start_refused) << "Start while the rollback is checked: " << start_why;
  EXPECT_NE(std::string(start_why).find("rollback"), std::string::npos) << start_why;
  EXPECT_TRUE(alarm) << "CALIBRATION_INVALID with detail NoPrevious";
  EXPECT_DOUBLE_EQ(x_after, x_before) << "the cell's calibration is unchanged";
  EXPECT_DOUBLE_EQ(x_of(file), 123);
  EXPECT_FALSE(std::filesystem::exists(app::previous_calibration_file(file)));
}
