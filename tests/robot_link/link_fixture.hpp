#pragma once
// Shared set-up of the robot-link tests and programs: the IRB 6700 model,
// reachable scan/calibration poses and a short cut path, built from forward
// kinematics so every target is reachable by construction.
#include <vector>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"
#include "config/cell_config.hpp"
#include "drivers/robot_link/robot_link.hpp"
#include "sim/robot/robot_simulator.hpp"

namespace ovicut::test {

inline Joints deg(double a, double b, double c, double d, double e, double f) {
  return {deg2rad(a), deg2rad(b), deg2rad(c), deg2rad(d), deg2rad(e), deg2rad(f)};
}

inline config::RobotLinkConfig link_config() {
  config::RobotLinkConfig c;
  c.node_id = 2;
  return c;
}

inline sim::RobotSimConfig robot_config(double speed_scale = 1.0) {
  sim::RobotSimConfig s;
  s.link = link_config();
  s.model.model = "IRB 6700-200/2.60";
  s.model.opw = kin::irb6700_200_260_parameters();
  s.model.limits = kin::irb6700_200_260_limits();
  s.model.joint_speed = kin::irb6700_200_260_speeds();
  s.model.park = deg(0, 0, 0, 0, 30, 0);
  s.model.speed_mm_s = 250;
  for (const Joints& q : {deg(20, 10, -10, 0, 45, 0), deg(-20, 5, 0, 10, 40, 0), deg(0, 20, -20, 0, 60, 30)})
    s.scan_poses.push_back(kin::forward(s.model.opw, q));
  s.calib_poses = {deg(10, 0, 0, 0, 30, 0), deg(-10, 10, -5, 0, 50, 0)};
  s.tool.t = Vec3(0, 0, 350);
  s.speed_scale = speed_scale;
  s.max_waypoints = 400;
  return s;
}

// n tool poses of {U} in the robot base, 10 mm apart along y.
inline std::vector<drivers::PathPoint> test_path(const sim::RobotSimConfig& s, int n = 20) {
  const Pose start = kin::forward(s.model.opw, deg(0, 15, -15, 0, 60, 0)) * s.tool;
  std::vector<drivers::PathPoint> p;
  for (int i = 0; i < n; ++i) {
    drivers::PathPoint w;
    w.p = start.t + Vec3(0, 10.0 * i - 100.0, 0);
    w.q = Quat(start.R);
    p.push_back(w);
  }
  return p;
}

// A gate the tests switch; it records what it was asked.
struct TestGate final : drivers::CommandGate {
  bool allow = true;
  int asked = 0;
  drivers::RobotCommand last = drivers::RobotCommand::None;
  bool permit(const drivers::RobotLink&, drivers::RobotCommand cmd, int) override {
    ++asked;
    last = cmd;
    return allow;
  }
};

}  // namespace ovicut::test
