// The candidate poses: each kept one reachable by the scanning robot and
// looking at the centre line from its stand-off; the keep-out check fires
// for a scanner inside a box or within the clearance; the pose on the
// circle looks where it should; a target behind the carcass is not seen.
#include <gtest/gtest.h>

#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "sim/scan_design/candidate_poses.hpp"
#include "sim/scan_design/visibility.hpp"
#include "sim/scanner/scan_pose_design.hpp"
#include "sim/scanner/scan_set.hpp"

namespace ovicut::sim {
namespace {

TEST(CandidatePoses, OnTheCircleLookingInward) {
  const CandidateGrid g;
  const Pose T = scanner_pose_on_circle(g, 30, 1200, 15, 640, 0);
  EXPECT_NEAR(std::hypot(T.t.x() - 1400, T.t.y()), 740, 1e-9);
  EXPECT_NEAR(T.t.z(), 1200, 1e-9);
  const Vec3 z = T.R.col(2);
  EXPECT_NEAR(std::asin(z.z()), deg2rad(15), 1e-9);
  EXPECT_LT(z.head<2>().dot(T.t.head<2>() - Eigen::Vector2d(1400, 0)), 0);  // toward the centre line
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-12);
  EXPECT_LT(T.R.col(1).z(), 0);  // landscape: image y down
  const Pose P = scanner_pose_on_circle(g, 30, 1200, 15, 640, 90);
  EXPECT_LT(P.R.col(0).z(), 0);  // portrait: image x down
  EXPECT_NEAR(P.R.determinant(), 1.0, 1e-12);
}

TEST(CandidatePoses, KeepOutFiresInsideAndWithinTheClearance) {
  KeepOut k;
  k.boxes = {{"hook", Vec3(0, 0, 0), Vec3(100, 100, 100)}};
  k.clearance_mm = 50;
  EXPECT_EQ(keep_out_violation(k, Vec3(500, 500, 500), Vec3(400, 400, 400), Vec3(50, 50, 50)), "hook");
  EXPECT_EQ(keep_out_violation(k, Vec3(500, 50, 50), Vec3(140, 50, 50), Vec3(300, 50, 50)), "hook");  // 40 mm off
  EXPECT_EQ(keep_out_violation(k, Vec3(500, 50, 50), Vec3(160, 50, 50), Vec3(300, 50, 50)), "");      // 60 mm off
  // a segment passing through the box with both ends outside
  EXPECT_EQ(keep_out_violation(k, Vec3(-300, 50, 50), Vec3(400, 50, 50), Vec3(500, 50, 50)), "hook");
}

TEST(CandidatePoses, KeptOnesAreReachableAndClear) {
  const config::CellConfig cfg = sim_test_config();
  CandidateCounts n;
  const auto c = make_candidates(cfg, CandidateGrid{}, KeepOut{}, n);
  EXPECT_EQ(n.generated, 7 * 2 * 9 * 6 * 2);
  EXPECT_GT(n.unreachable, 0);  // the grid reaches past the arm: the filter fires
  EXPECT_GT(n.collides, 0);     // and into the clamps
  EXPECT_EQ(static_cast<int>(c.size()), n.generated - n.unreachable - n.collides);
  std::vector<config::ScanPose> poses;
  for (const auto& x : c) poses.push_back(x.pose);
  EXPECT_TRUE(check_scan_poses_reachable(poses, cfg.scan_robot));
  for (const auto& x : c) {
    const Pose S = scanner_in_O2(cfg.sim, x.pose.flange);
    EXPECT_LT((S.t - x.scanner_O2.t).norm(), 1e-6) << x.label;
    EXPECT_LT(kin::forward(cfg.scan_robot.opw, x.q).t.x() - x.pose.flange.t.x(), 1e-6) << x.label;
  }
}

TEST(Visibility, SeesTheBackNotTheBelly) {
  const config::CellConfig cfg = sim_test_config();
  const CarcassModel carcass = CarcassModel::nominal();
  const ViewCheck v{cfg.scanner, cfg.sim};
  const Pose T = scanner_pose_on_circle(CandidateGrid{}, 0, 1100, 0, 640, 0);
  // the ray from the scanner along its axis hits the back
  double hit = 0;
  Vec3 n;
  ASSERT_TRUE(carcass.intersect(T.t, T.R.col(2), hit, n));
  CoverageTarget back;
  back.p = T.t + hit * T.R.col(2);
  back.n = n;
  back.max_spacing_mm = 4;
  EXPECT_TRUE(sees(v, carcass, T, back));
  EXPECT_NEAR(view_spacing(v, carcass, T, back), cfg.sim.point_spacing_mm * hit / cfg.scanner.working_distance_mm, 0.1);
  back.max_spacing_mm = 1;  // denser than the scanner gives there
  EXPECT_FALSE(sees(v, carcass, T, back));
  // the far side along the same line: occluded (and facing away)
  ASSERT_TRUE(carcass.intersect(T.t + (hit + 400) * T.R.col(2), -T.R.col(2), hit, n));
  CoverageTarget belly;
  belly.p = T.t + (hit + 400) * T.R.col(2) - hit * T.R.col(2);
  belly.n = n;
  belly.max_spacing_mm = 100;
  EXPECT_FALSE(sees(v, carcass, T, belly));
}

}  // namespace
}  // namespace ovicut::sim
