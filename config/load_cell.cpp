#include "config/load_sections.hpp"

namespace ovicut::config::detail {

void load_capacity(Section s, CapacityConfig& c) {
  c.max_points_per_scan = s.int32("max_points_per_scan", 1000, 5'000'000);
  c.max_scans = s.int32("max_scans", 1, 256);
  c.max_calibration_samples = s.int32("max_calibration_samples", 10, 512);
  c.max_waypoints_per_cut = s.int32("max_waypoints_per_cut", 2, 10000);
  s.finish();
}

void load_timing(Section s, TimingConfig& t) {
  t.control_period_ms = s.int32("control_period_ms", 1, 100);
  s.finish();
}

void load_safety(Section s, SafetyConfig& c) {
  c.debounce_ms = s.int32("debounce_ms", 0, 1000);
  s.finish();
}

void load_paths(Section s, PathsConfig& p) {
  p.journal = s.string("journal");
  p.status = s.string("status");
  p.control_socket = s.string("control_socket");
  p.output_dir = s.string("output_dir");
  s.finish();
}

void load_sim(Section s, SimConfig& c) {
  c.seed = static_cast<std::uint64_t>(s.integer("seed", 0, INT64_MAX));
  c.true_X = s.pose("true_X");
  c.true_Y = s.pose("true_Y");
  c.true_Z = s.pose("true_Z");
  c.scanner_noise_mm = s.real("scanner_noise_mm", 0, 10);
  c.stray_fraction = s.real("stray_fraction", 0, 0.5);
  c.hole_fraction = s.real("hole_fraction", 0, 0.5);
  c.point_spacing_mm = s.real("point_spacing_mm", 0.1, 50);
  c.scanner_max_incidence_deg = s.real("scanner_max_incidence_deg", 0, 90);
  c.time_scale = s.real("time_scale", 1, 1e6);
  c.calibration_samples = s.int32("calibration_samples", 10, 512);
  c.robot_speed_deg_s = s.real("robot_speed_deg_s", 1, 1000);
  s.finish();
}

}  // namespace ovicut::config::detail
