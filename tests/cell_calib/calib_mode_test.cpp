// The cell's calibration mode (issue 6) on the simulated cell: the robots,
// the scanner and the solver as in production, the interlock table in
// Mode::Calibration (C1), the plant monitor (sim/plant_monitor) watching the plant.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "algo/calib/so3.hpp"
#include "app/cli/sim_cell/sim_cell.hpp"
#include "app/core/calib_files/calib_json.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ovicut-calib-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

cli::SimRunOptions calib_options(const std::string& file) {
  cli::SimRunOptions o;
  o.calibrate = true;
  o.carcasses = 0;  // an empty hook
  o.valve_terminal = cli::SimValveTerminal::InProcess;
  o.progress = false;
  o.calibration_file = file;
  return o;
}

// What the controller saw of the robots over the run.
struct MotionWatch {
  std::uint64_t steps = 0, scan_moving = 0, cut_moving = 0, both_moving = 0, calibrating = 0;
  void operator()(cli::SimCell& s) {
    ++steps;
    const bool a = s.cell().scan_link().status().moving, c = s.cell().cut_link().status().moving;
    scan_moving += a ? 1 : 0;
    cut_moving += c ? 1 : 0;
    both_moving += a && c ? 1 : 0;
    calibrating += s.cell().calibrating() ? 1 : 0;
  }
};

double angle_deg(const Mat3& a, const Mat3& b) { return rad2deg(calib::so3_log(a.transpose() * b).norm()); }

}  // namespace

// The whole mode: 20 pose pairs, the solve, calib.json, X and Y handed to the
// cell. Tolerance from the noise: every reported pose (A, C) and the measured
// target (B) carries 0.05 deg / 0.1 mm per axis ([calibration] noise_*). With
// these 20 pairs the solver predicts standard deviations of 0.013-0.05 deg and
// 0.24-0.51 mm per component (cell_calib_pose_design); the errors must lie
// within 4 of its reported standard deviations per component (its uncertainty
// is checked against the truth in tests/calib), and under 0.2 deg and 2.5 mm
// (about 4 of the largest) in any case.
TEST(CellCalibration, RecoversXAndYOnTheSimulatedCell) {
  const auto cfg = config::load_embedded_sim();
  ASSERT_GE(cfg.calibration.scan_robot_poses.size(), 12u);
  const std::string dir = scratch("recover");
  auto o = calib_options(dir + "/calib.json");
  auto watch = std::make_shared<MotionWatch>();
  o.on_step = [watch](cli::SimCell& s) { (*watch)(s); };
  cli::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.end_state, "Complete");
  EXPECT_EQ(r.interlock_violations, 0u);
  for (const auto& v : r.violations) ADD_FAILURE() << v;
  EXPECT_EQ(sim.cell().calibrations_done(), 1u);
  EXPECT_FALSE(sim.cell().calibrating());
  // C1 as the controller saw it: never both robots moving; both did move.
  EXPECT_EQ(watch->both_moving, 0u);
  EXPECT_GT(watch->scan_moving, 100u);
  EXPECT_GT(watch->cut_moving, 100u);
  EXPECT_GT(watch->calibrating, 1000u);
  EXPECT_FALSE(sim.cell().cutter_commanded());

  const auto& res = sim.cell().calibration_run().result();
  EXPECT_EQ(res.samples_total, cfg.calibration.scan_robot_poses.size());
  EXPECT_EQ(res.outliers, 0u);
  auto f = app::read_calib_json(dir + "/calib.json");
  ASSERT_TRUE(f.has_value()) << f.error();
  EXPECT_EQ(f->samples_total, static_cast<int>(cfg.calibration.scan_robot_poses.size()));
  EXPECT_FALSE(f->date.empty());
  ASSERT_TRUE(app::check_validity(*f, cfg.calibration, std::chrono::system_clock::now()).has_value());

  const double ex_deg = angle_deg(f->X.R, cfg.sim.true_X.R), ey_deg = angle_deg(f->Y.R, cfg.sim.true_Y.R);
  const double ex_mm = (f->X.t - cfg.sim.true_X.t).norm(), ey_mm = (f->Y.t - cfg.sim.true_Y.t).norm();
  std::printf("calibration mode: %.1f s simulated in %llu steps\n", r.sim_seconds,
              static_cast<unsigned long long>(r.steps));
  std::printf("calibration mode: %zu samples, rms %.4f deg / %.4f mm; error X %.4f deg %.3f mm, Y %.4f deg %.3f mm\n",
              res.samples_total, res.rms_rot_deg, res.rms_mm, ex_deg, ex_mm, ey_deg, ey_mm);
  std::printf("  reported std X: %.4f %.4f %.4f deg, %.3f %.3f %.3f mm; Y: %.4f %.4f %.4f deg, %.3f %.3f %.3f mm\n",
              f->std_X.rot_deg(0), f->std_X.rot_deg(1), f->std_X.rot_deg(2), f->std_X.trans_mm(0), f->std_X.trans_mm(1),
              f->std_X.trans_mm(2), f->std_Y.rot_deg(0), f->std_Y.rot_deg(1), f->std_Y.rot_deg(2), f->std_Y.trans_mm(0),
              f->std_Y.trans_mm(1), f->std_Y.trans_mm(2));
  EXPECT_LT(ex_deg, 0.2);
  EXPECT_LT(ey_deg, 0.2);
  EXPECT_LT(ex_mm, 2.5);
  EXPECT_LT(ey_mm, 2.5);
  const Vec3 rx = rad2deg(1.0) * calib::so3_log(cfg.sim.true_X.R.transpose() * f->X.R);
  const Vec3 ry = rad2deg(1.0) * calib::so3_log(cfg.sim.true_Y.R.transpose() * f->Y.R);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(rx(k)), 4 * f->std_X.rot_deg(k) + 1e-4) << "X rotation component " << k;
    EXPECT_LT(std::abs(ry(k)), 4 * f->std_Y.rot_deg(k) + 1e-4) << "Y rotation component " << k;
    EXPECT_LT(std::abs(f->X.t(k) - cfg.sim.true_X.t(k)), 4 * f->std_X.trans_mm(k) + 1e-3) << "X translation " << k;
    EXPECT_LT(std::abs(f->Y.t(k) - cfg.sim.true_Y.t(k)), 4 * f->std_Y.trans_mm(k) + 1e-3) << "Y translation " << k;
  }
}

// C1: no calibration with a carcass on the hook. An alarm, and the mode does
// not run: no robot moves, nothing is saved.
TEST(CellCalibration, RefusedWithACarcassOnTheHook) {
  const auto cfg = config::load_embedded_sim();
  const std::string dir = scratch("carcass");
  auto o = calib_options(dir + "/calib.json");
  o.carcasses = 1;  // a carcass hangs on the hook
  auto watch = std::make_shared<MotionWatch>();
  o.on_step = [watch](cli::SimCell& s) { (*watch)(s); };
  cli::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.end_state, "Stopped");
  EXPECT_TRUE(sim.cell().alarms().active(app::AlarmCode::InterlockRefused));
  EXPECT_EQ(sim.cell().calibrations_done(), 0u);
  EXPECT_EQ(watch->calibrating, 0u);
  EXPECT_EQ(watch->scan_moving + watch->cut_moving, 0u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/calib.json"));
  EXPECT_EQ(r.interlock_violations, 0u);
  EXPECT_TRUE(r.carcasses.empty());  // no carcass cycle ran either
}

// A pose list shorter than the method needs: refused at Start with
// CALIBRATION_INVALID, no motion, no file.
TEST(CellCalibration, TooShortAPoseListIsRefused) {
  auto cfg = config::load_embedded_sim();
  cfg.calibration.scan_robot_poses.resize(5);
  cfg.calibration.cut_robot_poses.resize(5);
  const std::string dir = scratch("short");
  auto o = calib_options(dir + "/calib.json");
  auto watch = std::make_shared<MotionWatch>();
  o.on_step = [watch](cli::SimCell& s) { (*watch)(s); };
  cli::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.end_state, "Stopped");
  EXPECT_TRUE(sim.cell().alarms().active(app::AlarmCode::CalibrationInvalid));
  EXPECT_EQ(sim.cell().calibration_run().failure().reason, app::CalibFailure::BadPoseList);
  EXPECT_EQ(watch->scan_moving + watch->cut_moving, 0u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/calib.json"));
}

// A degenerate pose list (two pose pairs, alternated: all relative rotations
// about one axis) runs the whole sequence, and the solver refuses it:
// CALIBRATION_INVALID, and the calib.json already there is left untouched.
TEST(CellCalibration, DegenerateSetSavesNothing) {
  auto cfg = config::load_embedded_sim();
  const auto s0 = cfg.calibration.scan_robot_poses.at(0), s1 = cfg.calibration.scan_robot_poses.at(1);
  const auto c0 = cfg.calibration.cut_robot_poses.at(0), c1 = cfg.calibration.cut_robot_poses.at(1);
  cfg.calibration.scan_robot_poses.clear();
  cfg.calibration.cut_robot_poses.clear();
  for (int i = 0; i < 12; ++i) {
    cfg.calibration.scan_robot_poses.push_back(i % 2 ? s1 : s0);
    cfg.calibration.cut_robot_poses.push_back(i % 2 ? c1 : c0);
  }
  const std::string dir = scratch("degenerate");
  const std::string file = dir + "/calib.json";
  { std::ofstream(file) << "previous calibration\n"; }
  auto o = calib_options(file);
  cli::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.end_state, "Stopped");
  EXPECT_EQ(r.interlock_violations, 0u);
  EXPECT_TRUE(sim.cell().alarms().active(app::AlarmCode::CalibrationInvalid));
  const auto& f = sim.cell().calibration_run().failure();
  EXPECT_EQ(f.reason, app::CalibFailure::SolveFailed);
  EXPECT_NE(std::string(f.text).find("degenerate"), std::string::npos) << f.text;
  EXPECT_EQ(sim.cell().calibration_run().samples_taken(), 12u);
  EXPECT_EQ(sim.cell().calibrations_done(), 0u);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "previous calibration");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}), 1);
}
