#include "config/load_sections.hpp"

namespace ovicut::config::detail {
namespace {
std::vector<Joints> joint_rows(Section& s, const char* key) {
  std::vector<Joints> out;
  for (const auto& row : s.real_rows(key, -720, 720, 6, 512)) {
    Joints q{};
    for (std::size_t i = 0; i < 6; ++i) q[i] = deg2rad(row[i]);
    out.push_back(q);
  }
  return out;
}
}  // namespace

void load_calibration(Section s, CalibrationConfig& c) {
  c.file = s.string("file");
  c.method = s.choice("method", {"robust", "paper"}) == 0 ? "robust" : "paper";
  c.noise_rot_deg = s.real("noise_rot_deg", 0, 10);
  c.noise_mm = s.real("noise_mm", 0, 100);
  c.max_age_days = s.int32("max_age_days", 1, 3650);
  c.max_residual_rot_deg = s.real("max_residual_rot_deg", 0, 45);
  c.max_residual_mm = s.real("max_residual_mm", 0, 1000);
  {
    Section p = s.table("paper");
    c.mu = p.reals<4>("mu", 0, 1e6);
    c.svrg_m = p.int32("m", 1, 1000);
    c.eta0 = p.real("eta0", 1e-9, 100);
    c.max_iterations = p.int32("max_iterations", 1, 10'000'000);
    c.tolerance = p.real("tolerance", 0, 1);
    p.finish();
  }
  c.scan_robot_poses = joint_rows(s, "scan_robot_poses_deg");
  c.cut_robot_poses = joint_rows(s, "cut_robot_poses_deg");
  if (c.scan_robot_poses.size() != c.cut_robot_poses.size()) {
    s.fail("cut_robot_poses_deg", std::to_string(c.cut_robot_poses.size()) + " rows for " +
                                      std::to_string(c.scan_robot_poses.size()) +
                                      " scan robot poses (expected one cutting-robot pose per scanning-robot pose)");
  }
  s.finish();
}

}  // namespace ovicut::config::detail
