// The robot simulator's motion is realistic: joint moves are synchronised
// trapezoids within every axis's speed and acceleration (a short move never
// reaches full speed), paths run at the Cartesian speed with acceleration at
// their ends and slow down through corners as their zone demands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "rig.hpp"

namespace ovicut::test {
namespace {

// Speeds of the IRB 6700 test model, accelerations twice the speed (full speed in 0.5 s).
sim::RobotSimConfig profile_config() {
  sim::RobotSimConfig c = robot_config();
  for (std::size_t i = 0; i < 6; ++i) c.model.joint_accel[i] = 2.0 * c.model.joint_speed[i];
  c.model.accel_mm_s2 = 1500;
  c.model.zone_mm = 1;
  return c;
}

struct Sampled {
  double duration_s = 0;
  double peak_speed = 0;  // rad/s of axis `axis`
  double peak_accel = 0;  // rad/s^2 of axis `axis`, from speeds 1 ms apart
  double worst_sync = 0;  // |fraction of axis a - fraction of axis b| over the move
};

// Commands GoCalibPose `k` from where the robot stands and samples its joints every 1 ms.
Sampled sample_joint_move(Rig& r, int k, std::size_t axis, std::size_t other) {
  Sampled s;
  const Joints from = r.robot.joints(), to = r.rcfg.calib_poses[static_cast<std::size_t>(k)];
  EXPECT_TRUE(r.link.go_calib_pose(k));
  EXPECT_TRUE(r.run_until([&] { return r.robot.moving(); }, 200));
  Joints prev = r.robot.joints();
  double prev_v = 0;
  int ms = 0;
  while (r.robot.moving() && ms < 20000) {
    r.tick();
    ++ms;
    const Joints q = r.robot.joints();
    const double v = std::abs(q[axis] - prev[axis]) / 1e-3;
    s.peak_speed = std::max(s.peak_speed, v);
    if (ms > 1) s.peak_accel = std::max(s.peak_accel, std::abs(v - prev_v) / 1e-3);  // from the 2nd speed on
    const double fa = (q[axis] - from[axis]) / (to[axis] - from[axis]);
    const double fb = (q[other] - from[other]) / (to[other] - from[other]);
    s.worst_sync = std::max(s.worst_sync, std::abs(fa - fb));
    prev = q;
    prev_v = v;
  }
  // The move began in the tick before `moving()` was first seen.
  s.duration_s = (ms + 1) * 1e-3;
  return s;
}

TEST(RobotMotionProfile, ALongJointMoveTakesTheTrapezoidsTime) {
  sim::RobotSimConfig c = profile_config();
  // Axis 1 travels 120 deg, axis 2 20 deg: axis 1 limits speed and acceleration.
  c.calib_poses = {deg(120, 20, 0, 0, 30, 0)};
  Rig r(c);
  ASSERT_TRUE(r.connect());
  const double v = c.model.joint_speed[0], a = c.model.joint_accel[0], d = deg2rad(120);
  ASSERT_GT(d, v * v / a);  // long enough to cruise
  const double want = d / v + v / a;
  const Sampled s = sample_joint_move(r, 0, 0, 1);
  EXPECT_NEAR(s.duration_s, want, 0.003) << "want " << want << " s";
  EXPECT_NEAR(s.peak_speed, v, 0.01 * v);
  EXPECT_LE(s.peak_accel, a * 1.02);
  EXPECT_LT(s.worst_sync, 1e-6);  // the axes start and stop together
}

TEST(RobotMotionProfile, AShortJointMoveNeverReachesFullSpeed) {
  sim::RobotSimConfig c = profile_config();
  c.calib_poses = {deg(10, 0, 0, 0, 30, 3)};
  Rig r(c);
  ASSERT_TRUE(r.connect());
  const double v = c.model.joint_speed[0], a = c.model.joint_accel[0], d = deg2rad(10);
  ASSERT_LT(d, v * v / a);
  const Sampled s = sample_joint_move(r, 0, 0, 5);
  EXPECT_NEAR(s.duration_s, 2.0 * std::sqrt(d / a), 0.003);
  EXPECT_NEAR(s.peak_speed, std::sqrt(d * a), 0.02 * std::sqrt(d * a));
  EXPECT_LT(s.peak_speed, 0.5 * v);
  EXPECT_LE(s.peak_accel, a * 1.02);
}

// Runs `path` as cut path 1 and returns the time from its first waypoint to its end.
double run_path_s(Rig& r, const std::vector<drivers::PathPoint>& path) {
  EXPECT_TRUE(r.link.download_path(1, path));
  EXPECT_TRUE(r.run_until([&] { return r.link.download_state() != drivers::DownloadState::Sending; }, 1000));
  EXPECT_TRUE(r.link.run_path(1));
  EXPECT_TRUE(r.run_until([&] { return r.robot.progress() >= 1; }, 10000));  // at waypoint 0
  int ms = 0;
  while (r.robot.moving() && ms < 60000) {
    r.tick();
    ++ms;
  }
  return ms * 1e-3;
}

TEST(RobotMotionProfile, AStraightPathRunsAtItsSpeedWithAccelerationAtItsEnds) {
  Rig r(profile_config());
  ASSERT_TRUE(r.connect());
  const auto path = test_path(r.rcfg, 20);  // 190 mm
  const double v = 250, a = 1500, len = 190;
  const double t = run_path_s(r, path);
  EXPECT_NEAR(t, len / v + v / a, 0.004);
}

TEST(RobotMotionProfile, ACornerSlowsThePathAsItsZoneDemands) {
  // The same 200 mm with a right-angle corner in its middle: with a 1 mm zone
  // the corner is taken at sqrt(a r) (r = 1 mm), with zone 0 from rest.
  const auto corner_path = [](const sim::RobotSimConfig& c) {
    auto p = test_path(c, 11);  // 100 mm along y
    const Vec3 turn = p.back().p;
    for (int i = 1; i <= 10; ++i) {
      drivers::PathPoint w = p.back();
      w.p = turn + Vec3(10.0 * i, 0, 0);
      p.push_back(w);
    }
    return p;
  };
  const double v = 250, a = 1500;
  sim::RobotSimConfig straight_cfg = profile_config();
  Rig straight(straight_cfg);
  ASSERT_TRUE(straight.connect());
  const double t_straight = run_path_s(straight, test_path(straight_cfg, 21));
  EXPECT_NEAR(t_straight, 200 / v + v / a, 0.004);

  sim::RobotSimConfig zone_cfg = profile_config();
  Rig zoned(zone_cfg);
  ASSERT_TRUE(zoned.connect());
  const double t_zone = run_path_s(zoned, corner_path(zone_cfg));
  const double vc = std::sqrt(a * 1.0);  // blend radius 1 mm at 90 deg
  // Each half: from the corner speed to v (or rest) and back.
  const double half_extra = (v - vc) * (v - vc) / (2 * a * v);
  EXPECT_NEAR(t_zone, t_straight + 2 * half_extra, 0.01);

  sim::RobotSimConfig fine_cfg = profile_config();
  fine_cfg.model.zone_mm = 0;
  Rig fine(fine_cfg);
  ASSERT_TRUE(fine.connect());
  const double t_fine = run_path_s(fine, corner_path(fine_cfg));
  EXPECT_NEAR(t_fine, 2 * (100 / v + v / a), 0.01);  // two rest-to-rest moves
  EXPECT_GT(t_fine, t_zone);
}

}  // namespace
}  // namespace ovicut::test
