#include "app/planning/plan_params_from_config.hpp"

namespace ovicut::app {

plan::PlanParams plan_params_from_config(const config::CellConfig& cfg, const Pose& Y) {
  plan::PlanParams p;
  static_cast<plan::CuttingParams&>(p) = cfg.cutting;  // the same type: no field-by-field copy
  p.max_points =
      static_cast<std::size_t>(cfg.capacity.max_points_per_scan) * static_cast<std::size_t>(cfg.capacity.max_scans);
  p.max_waypoints_per_cut = static_cast<std::size_t>(cfg.capacity.max_waypoints_per_cut);
  p.max_scans = static_cast<std::size_t>(cfg.capacity.max_scans);
  p.scan_view.range_min_mm = cfg.scanner.range_min_mm;
  p.scan_view.range_max_mm = cfg.scanner.range_max_mm;
  p.scan_view.fov_h_deg = cfg.scanner.fov_h_deg;
  p.scan_view.fov_v_deg = cfg.scanner.fov_v_deg;
  p.scan_robot_base = Y.inverse().t;
  p.tool = cfg.cutter.tool;
  p.opw = cfg.cut_robot.opw;
  p.limits = cfg.cut_robot.limits;
  p.seed = cfg.cut_robot.park;
  return p;
}

bool crop_set_from_config(const config::CellConfig& cfg, cloud::CropSet& out) {
  bool all = true;
  for (const auto& b : cfg.crop_boxes)
    if (!out.add(cloud::Box{b.min.cast<float>(), b.max.cast<float>()})) all = false;
  return all;
}

}  // namespace ovicut::app
