#include "app/planning/plan_params_from_config.hpp"

namespace ovicut::app {

plan::PlanParams plan_params_from_config(const config::CellConfig& cfg, const Pose& Y) {
  const config::CuttingConfig& c = cfg.cutting;
  plan::PlanParams p;
  p.neck_ratio = c.neck_ratio;
  p.ratios = c.ratios;
  p.slab_mm = c.slab_mm;
  p.waypoint_spacing_mm = c.waypoint_spacing_mm;
  p.cut_depth_mm = c.cut_depth_mm;
  p.clearance_mm = c.clearance_mm;
  p.order = c.order;
  p.start_low_y = c.start_side == config::StartSide::LowY;
  p.centre_radius_mm = c.centre_radius_mm;
  p.voxel_mm = c.voxel_mm;
  p.outlier_k = c.outlier_k;
  p.min_slab_points = c.min_slab_points;
  p.height_min_mm = c.height_min_mm;
  p.height_max_mm = c.height_max_mm;
  p.width_min_mm = c.width_min_mm;
  p.width_max_mm = c.width_max_mm;
  p.facing_max_deg = c.facing_max_deg;
  p.part_gap_mm = c.part_gap_mm;
  p.foreleg_min_reach_mm = c.foreleg_min_reach_mm;
  p.max_points =
      static_cast<std::size_t>(cfg.capacity.max_points_per_scan) * static_cast<std::size_t>(cfg.capacity.max_scans);
  p.max_voxels = static_cast<std::size_t>(c.max_voxels);
  p.max_waypoints_per_cut = static_cast<std::size_t>(cfg.capacity.max_waypoints_per_cut);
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
