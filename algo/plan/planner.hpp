#pragma once
// The planner: from the merged scans (in a voxel grid, or an already
// downsampled cloud) to a checked cut plan (cutting-scheme.md). Pipeline:
//   centroids of the voxel grid -> outlier filter (density_filter.hpp)
//   -> landmarks (landmarks.hpp) -> slabs at cuts 1, 3..7 -> contour paths
//   (contour.hpp) -> size envelope (body width at cut 4, facing) -> cut 2 on
//   the surface (surface_path.hpp) -> tool poses, approach, retract
//   (tool_frame.hpp) -> transit via-points (transit.hpp) -> reachability
//   (reachability.hpp).
// All memory is reserved by the constructor from the capacities in
// PlanParams; planning allocates nothing afterwards (cut 2's band index,
// cloud::PointBuckets, is reserved too).
// Not thread-safe; one Planner per planning thread. The returned Plan lives
// in the Planner until the next call.
#include <array>
#include <span>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/plan/centre_line.hpp"
#include "algo/cloud/density_filter.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "algo/plan/contour.hpp"
#include "algo/plan/end_finder.hpp"
#include "algo/plan/plan_params.hpp"
#include "algo/plan/plan_types.hpp"
#include "algo/plan/surface_path.hpp"
#include "algo/plan/tip_visibility.hpp"

namespace ovicut::plan {

class Planner {
 public:
  explicit Planner(const PlanParams& prm);

  // Stage 1: voxel centroids (or a given downsampled cloud) -> outlier filter.
  // Returns the number of points kept.
  std::size_t prepare(const cloud::VoxelGrid& grid);
  std::size_t prepare(std::span<const cloud::Point> voxels);
  // The scanner pose ({S} in {O2}: Y^-1 A_i X) of each scan merged, for the
  // foreleg tip check (tip_visibility.hpp); kept until set again. False
  // (none kept: the check refuses every lopsided band, as without poses)
  // when there are more than PlanParams::max_scans.
  bool set_scanners(std::span<const Pose> scanners) { return tip_view_.set_scanners(scanners); }
  // Stage 2: landmarks, cuts, checks on the prepared cloud.
  Expected<const Plan*, PlanError> plan(std::size_t points_in);

  [[nodiscard]] std::span<const cloud::Point> filtered() const { return filtered_.points(); }
  [[nodiscard]] std::span<const cloud::Point> voxels() const { return voxels_.points(); }
  [[nodiscard]] const Plan& last() const { return plan_; }
  [[nodiscard]] const PlanParams& params() const { return prm_; }

 private:
  Expected<void, PlanError> horizontal_cut(int id, double z, std::span<const cloud::Point> slab,
                                           std::span<const cloud::Point> sparse, const Eigen::Vector2d& facing);
  // The tangent of waypoint i is taken between waypoints i -+ half_window.
  void finish_cut(Cut& cut, std::size_t half_window);

  PlanParams prm_;
  cloud::PointCloud voxels_, filtered_;
  cloud::DensityFilter filter_;
  CentreLine centre_;
  EndFinder tips_;
  TipVisibility tip_view_;
  std::array<cloud::PointCloud, 6> slabs_;
  std::array<cloud::PointCloud, 6> sparse_slabs_;  // the slabs' voxels the outlier filter removed (sparse_end.hpp)
  ContourTracer tracer_;
  std::vector<ContourPoint> contour_;
  SurfacePath cut2_;
  Plan plan_;
};

}  // namespace ovicut::plan
