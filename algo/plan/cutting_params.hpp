#pragma once
// The cutting scheme's parameters: the [cutting] section of the cell's
// configuration (config::CuttingConfig is this type) and the part of
// plan::PlanParams the planner reads from it. One type, so the loader, the
// defaults and the planner cannot drift apart. Millimetres and degrees.
#include <array>
#include <cstddef>
#include <cstdint>

namespace ovicut::plan {

// Each cut path runs from this side of the carcass ({O2} y).
enum class StartSide : std::uint8_t { LowY, HighY };

struct CuttingParams {
  double neck_ratio = 0.20;                                    // cut 1 between z_neck and z_foreleg
  std::array<double, 5> ratios{0.30, 0.50, 0.60, 0.67, 0.77};  // cuts 3..7 between z_foreleg and z_hindleg
  double slab_mm = 3.0;                                        // half-width of the slab around a cut plane
  double waypoint_spacing_mm = 10.0;
  double cut_depth_mm = 0.0;
  double clearance_mm = 50.0;
  std::array<int, 7> order{1, 2, 3, 4, 5, 6, 7};
  StartSide start_side = StartSide::LowY;
  double centre_radius_mm = 150.0;  // z_neck: lowest point within this of the centre line
  double voxel_mm = 2.0;            // voxel grid of the merged cloud (0 = off)
  int outlier_k = 16;               // density filter: minimum neighbours (algo/cloud/density_filter.hpp)
  int min_slab_points = 30;
  // size envelope (cutting-scheme.md)
  double height_min_mm = 800, height_max_mm = 1500;
  double width_min_mm = 200, width_max_mm = 500;
  double facing_max_deg = 15;
  // planner (docs/planning.md): a gap along a slab's contour longer than this
  // separates two parts; a foreleg tip reaches at least this far beyond the
  // body's widest point in the middle third of the height; the voxel grid
  // holds at most max_voxels voxels.
  double part_gap_mm = 25.0;
  double foreleg_min_reach_mm = 20.0;
  std::size_t max_voxels = 1000000;
};

}  // namespace ovicut::plan
