#include "sim/scanner/scan_pose_design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"

namespace ovicut::sim {

Mat3 rotation_from_rpy_deg(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(deg2rad(yaw), Vec3::UnitZ()) * Eigen::AngleAxisd(deg2rad(pitch), Vec3::UnitY()) *
          Eigen::AngleAxisd(deg2rad(roll), Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 rpy_deg_from_rotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(rad2deg(roll), rad2deg(pitch), rad2deg(yaw));
}

std::vector<config::ScanPose> design_scan_poses(const config::SimConfig& sim, const config::ScannerConfig& scanner,
                                                const ScanDesign& d) {
  std::vector<config::ScanPose> out;
  const double radius = d.back_mm + scanner.working_distance_mm;
  const double band = (d.z_high_mm - d.z_low_mm) / d.areas;
  for (int a = 0; a < d.areas; ++a) {
    const double z_aim = d.z_high_mm - (a + 0.5) * band;
    const double z_s = std::min(z_aim, d.max_scanner_z_mm);
    for (std::size_t j = 0; j < d.azimuth_deg.size(); ++j) {
      const double phi = deg2rad(d.azimuth_deg[j]);
      const Vec3 pos(d.centre_O2.x() + radius * std::cos(phi), d.centre_O2.y() + radius * std::sin(phi), z_s);
      const Vec3 aim(d.centre_O2.x(), d.centre_O2.y(), z_aim);
      const Vec3 z = (aim - pos).normalized();
      const Vec3 y = (Vec3(0, 0, -1) - z * z.dot(Vec3(0, 0, -1))).normalized();  // image down
      const Vec3 x = y.cross(z);
      Pose T;
      T.R.col(0) = x;
      T.R.col(1) = y;
      T.R.col(2) = z;
      T.t = pos;
      config::ScanPose sp;
      sp.area = a + 1;
      sp.index = static_cast<int>(j) + 1;
      sp.flange = sim.true_Y * T * sim.true_X.inverse();
      out.push_back(sp);
    }
  }
  return out;
}

Expected<void, std::string> check_scan_poses_reachable(const std::vector<config::ScanPose>& poses,
                                                       const config::RobotModelConfig& robot) {
  const bool dflt = robot.model.empty();
  const OpwParameters opw = dflt ? kin::irb1600_10_145_parameters() : robot.opw;
  const JointLimits lim = dflt ? kin::irb1600_10_145_limits() : robot.limits;
  for (const auto& p : poses) {
    if (!kin::inverse_nearest(opw, lim, p.flange, robot.park))
      return unexpected("scan pose area " + std::to_string(p.area) + " index " + std::to_string(p.index) +
                        " is out of the scanning robot's reach or joint limits");
  }
  return {};
}

SimFrames proposed_sim_frames() {
  SimFrames f;
  f.X = Pose{rotation_from_rpy_deg(0.25, -0.2, 0.3), Vec3(0.8, -1.2, 120.5)};
  f.Y = Pose{rotation_from_rpy_deg(0.05, -0.08, 180.15), Vec3(2701.5, -2.0, 0.8)};
  f.Z = Pose{rotation_from_rpy_deg(-0.2, 0.1, 0.3), Vec3(1.0, 0.6, 150.8)};
  return f;
}

std::string pose_toml(const Pose& p) {
  const Vec3 r = rpy_deg_from_rotation(p.R);
  char buf[256];
  std::snprintf(buf, sizeof buf, "{ position_mm = [%.3f, %.3f, %.3f], rpy_deg = [%.4f, %.4f, %.4f] }", p.t.x(), p.t.y(),
                p.t.z(), r.x(), r.y(), r.z());
  return buf;
}

std::string scan_poses_toml(const std::vector<config::ScanPose>& poses) {
  std::string s;
  for (const auto& p : poses) {
    const Vec3 r = rpy_deg_from_rotation(p.flange.R);
    char buf[320];
    std::snprintf(
        buf, sizeof buf,
        "[[scan.poses]]\narea = %d\nindex = %d\nposition_mm = [%.3f, %.3f, %.3f]\nrpy_deg = [%.4f, %.4f, %.4f]\n\n",
        p.area, p.index, p.flange.t.x(), p.flange.t.y(), p.flange.t.z(), r.x(), r.y(), r.z());
    s += buf;
  }
  return s;
}

config::CellConfig sim_test_config() {
  config::CellConfig c;
  c.scan_robot.model = "ABB IRB 1600-10/1.45";
  c.scan_robot.opw = kin::irb1600_10_145_parameters();
  c.scan_robot.limits = kin::irb1600_10_145_limits();
  const SimFrames f = proposed_sim_frames();
  c.sim.true_X = f.X;
  c.sim.true_Y = f.Y;
  c.sim.true_Z = f.Z;
  c.scan.poses = design_scan_poses(c.sim, c.scanner);
  return c;
}

}  // namespace ovicut::sim
