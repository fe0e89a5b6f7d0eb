// The designed scan poses: 25 of them, reachable by the IRB 1600, looking at
// the carcass from the working distance; printed as the TOML to paste into
// config/cell.sim.toml (run: sim_carcass_test --gtest_filter=ScanPoseDesign.*).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"
#include "sim/scanner/scan_pose_design.hpp"
#include "sim/scanner/scan_set.hpp"

namespace {
using namespace ovicut;
using namespace ovicut::sim;

TEST(ScanPoseDesign, TwentyFiveReachablePosesLookingAtTheBack) {
  const auto cfg = sim_test_config();
  const auto& poses = cfg.scan.poses;
  ASSERT_EQ(poses.size(), 25u);
  for (std::size_t i = 0; i < 25; ++i) {
    EXPECT_EQ(poses[i].area, static_cast<int>(i / 5) + 1);
    EXPECT_EQ(poses[i].index, static_cast<int>(i % 5) + 1);
  }
  ASSERT_TRUE(check_scan_poses_reachable(poses, cfg.scan_robot));
  const auto opw = kin::irb1600_10_145_parameters();
  const auto lim = kin::irb1600_10_145_limits();
  double prev_z = 1e30;
  for (const auto& p : poses) {
    const auto q = kin::inverse_nearest(opw, lim, p.flange, Joints{});
    ASSERT_TRUE(q);
    EXPECT_TRUE(lim.contains(q->q));
    const Pose f = kin::forward(opw, q->q);
    EXPECT_LT((f.t - p.flange.t).norm(), 1e-6);
    EXPECT_LT((f.R - p.flange.R).norm(), 1e-9);
    const Pose S = scanner_in_O2(cfg.sim, p.flange);
    const Vec3 axis = S.R.col(2);
    EXPECT_LT(axis.x(), -std::cos(deg2rad(50)));  // toward -x of {O2}: the carcass's back
    // ~640 mm from the nominal back (100 mm off the centre line)
    EXPECT_NEAR(std::hypot(S.t.x() - 1400, S.t.y()) - 100, cfg.scanner.working_distance_mm, 5.0);
    if (p.index == 1) {
      EXPECT_LT(S.t.z(), prev_z + 1e-9);
      prev_z = S.t.z();
    }  // areas top to bottom
    if (p.index == 1) {
      EXPECT_LT(S.t.y(), -300);
    }  // index 1 at low y
    if (p.index == 5) {
      EXPECT_GT(S.t.y(), 300);
    }
  }
}

TEST(ScanPoseDesign, UnreachablePoseIsNamed) {
  auto cfg = sim_test_config();
  cfg.scan.poses[7].flange.t.z() += 2000;
  auto r = check_scan_poses_reachable(cfg.scan.poses, cfg.scan_robot);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("area 2 index 3"), std::string::npos) << r.error();
}

TEST(ScanPoseDesign, RpyRoundTripAndPrintsToml) {
  const Mat3 R = rotation_from_rpy_deg(12.5, -33.0, 171.0);
  const Vec3 r = rpy_deg_from_rotation(R);
  EXPECT_NEAR(r.x(), 12.5, 1e-9);
  EXPECT_NEAR(r.y(), -33.0, 1e-9);
  EXPECT_NEAR(r.z(), 171.0, 1e-9);
  const auto cfg = sim_test_config();
  const std::string toml = scan_poses_toml(cfg.scan.poses);
  EXPECT_NE(toml.find("[[scan.poses]]\narea = 1\nindex = 1\nposition_mm = ["), std::string::npos);
  const auto f = proposed_sim_frames();
  std::printf("# ---- scan poses (paste into config/cell.sim.toml) ----\n%s", toml.c_str());
  std::printf("# ---- [sim] frames ----\ntrue_X = %s\ntrue_Y = %s\ntrue_Z = %s\n", pose_toml(f.X).c_str(),
              pose_toml(f.Y).c_str(), pose_toml(f.Z).c_str());
}

}  // namespace
