#pragma once
// Everything the planner needs from the cell configuration (the app fills it
// from config::CellConfig: algo knows no configuration). Millimetres and
// radians.
#include <array>
#include <cstddef>

#include "algo/base/pose.hpp"
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::plan {

struct PlanParams {
  // cutting scheme (config [cutting])
  double neck_ratio = 0.20;
  std::array<double, 5> ratios{0.30, 0.50, 0.60, 0.67, 0.77};  // cuts 3..7
  double slab_mm = 3.0;
  double waypoint_spacing_mm = 10.0;
  double cut_depth_mm = 0.0;
  double clearance_mm = 50.0;
  std::array<int, 7> order{1, 2, 3, 4, 5, 6, 7};
  bool start_low_y = true;
  double centre_radius_mm = 150.0;
  double voxel_mm = 2.0;
  int outlier_k = 16;
  int min_slab_points = 30;
  double height_min_mm = 800, height_max_mm = 1500;
  double width_min_mm = 200, width_max_mm = 500;
  double facing_max_deg = 15;
  // A gap along a slab's contour longer than this separates two parts.
  double part_gap_mm = 25.0;
  // A foreleg tip must lie this much farther from the centre line than the
  // body's widest point in the middle third of the height.
  double foreleg_min_reach_mm = 20.0;
  // A foreleg tip is the centroid of the points within tip_band_mm of the
  // foreleg's largest distance from the centre line (cutting-scheme.md).
  double tip_band_mm = 5.0;
  // Support below which a landmark is refused (landmarks.support): points
  // in a foreleg's tip band, points within 1 mm of the neck's end.
  int min_tip_points = 12;
  int min_neck_points = 4;
  // capacities
  std::size_t max_points = 300000 * 32;  // points read (merged)
  std::size_t max_voxels = 2000000;      // voxels after downsampling
  std::size_t max_waypoints_per_cut = 400;
  // the cell
  Vec3 scan_robot_base = Vec3(2700, 0, 0);  // {O1} origin in {O2}: the back faces it
  Pose tool;                                // {U} in {E2}
  OpwParameters opw;                        // cutting robot
  JointLimits limits;
  Joints seed{};            // IK seed for the first cut (the park position)
  bool check_reach = true;  // false only in tests of geometry alone
};

}  // namespace ovicut::plan
