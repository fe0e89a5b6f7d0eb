// The shipped calibration pose pairs (config/cell.sim.toml, cell.example.toml):
// inside both arms' joint limits, the target on the cutting robot's flange in
// the scanner's working range and field of view at every pair (in the
// simulator's true cell and in the nominal one the poses were designed on),
// and enough rotation diversity for the solver (its noise-free solve is exact
// and not degenerate).
#include <gtest/gtest.h>

#include <cmath>

#include "algo/calib/robust.hpp"
#include "algo/calib/so3.hpp"
#include "algo/kinematics/opw.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {

struct View {
  double range_mm, h_deg, v_deg;
};

// The target {T} seen from the scanner {S}: B = (A X)^-1 Y C Z.
View view_of(const config::CellConfig& c, const Joints& qs, const Joints& qc, const Pose& X, const Pose& Y,
             const Pose& Z) {
  const Pose A = kin::forward(c.scan_robot.opw, qs);
  const Pose C = kin::forward(c.cut_robot.opw, qc);
  const Pose B = (A * X).inverse() * Y * C * Z;
  return View{B.t.z(), rad2deg(std::atan2(B.t.x(), B.t.z())), rad2deg(std::atan2(B.t.y(), B.t.z()))};
}

void check_config(const config::CellConfig& c, const char* name) {
  SCOPED_TRACE(name);
  const auto& sp = c.calibration.scan_robot_poses;
  const auto& cp = c.calibration.cut_robot_poses;
  ASSERT_GE(sp.size(), 12u);
  ASSERT_EQ(sp.size(), cp.size());
  const Pose Xn{Mat3::Identity(), Vec3(0, 0, 120)};
  const Pose Yn{calib::so3_exp(Vec3(0, 0, kPi)), Vec3(2700, 0, 0)};
  const Pose Zn{Mat3::Identity(), Vec3(0, 0, 150)};
  auto samples = std::make_unique<calib::SampleSet>();
  for (std::size_t i = 0; i < sp.size(); ++i) {
    SCOPED_TRACE("pose pair " + std::to_string(i));
    EXPECT_TRUE(c.scan_robot.limits.contains(sp[i]));
    EXPECT_TRUE(c.cut_robot.limits.contains(cp[i]));
    for (const View v :
         {view_of(c, sp[i], cp[i], c.sim.true_X, c.sim.true_Y, c.sim.true_Z), view_of(c, sp[i], cp[i], Xn, Yn, Zn)}) {
      EXPECT_GE(v.range_mm, c.scanner.range_min_mm + 50);
      EXPECT_LE(v.range_mm, c.scanner.range_max_mm - 50);
      EXPECT_LE(std::abs(v.h_deg), c.scanner.fov_h_deg / 2 - 5);
      EXPECT_LE(std::abs(v.v_deg), c.scanner.fov_v_deg / 2 - 5);
    }
    const Pose A = kin::forward(c.scan_robot.opw, sp[i]);
    const Pose C = kin::forward(c.cut_robot.opw, cp[i]);
    samples->push_back(calib::Sample{A, (A * c.sim.true_X).inverse() * c.sim.true_Y * C * c.sim.true_Z, C});
  }
  calib::RobustOptions ro;
  const auto out = calib::solve_robust(samples->span(), ro);
  ASSERT_TRUE(out.has_value()) << out.error().message();
  EXPECT_LT(rad2deg(calib::so3_log(out->est.X.R.transpose() * c.sim.true_X.R).norm()), 1e-6);
  EXPECT_LT((out->est.Y.t - c.sim.true_Y.t).norm(), 1e-4);
}

}  // namespace

TEST(CalibrationPoses, ShippedSimConfig) { check_config(config::load_embedded_sim(), "cell.sim.toml"); }

TEST(CalibrationPoses, ShippedExampleConfig) {
  check_config(config::load_file(std::string(OVICUT_SOURCE_DIR) + "/config/cell.example.toml"), "cell.example.toml");
}

// The two files ship the same lists.
TEST(CalibrationPoses, ExampleMatchesSim) {
  const auto a = config::load_embedded_sim();
  const auto b = config::load_file(std::string(OVICUT_SOURCE_DIR) + "/config/cell.example.toml");
  ASSERT_EQ(a.calibration.scan_robot_poses.size(), b.calibration.scan_robot_poses.size());
  for (std::size_t i = 0; i < a.calibration.scan_robot_poses.size(); ++i) {
    EXPECT_EQ(a.calibration.scan_robot_poses[i], b.calibration.scan_robot_poses[i]);
    EXPECT_EQ(a.calibration.cut_robot_poses[i], b.calibration.cut_robot_poses[i]);
  }
}
