#pragma once
// Shared set-up of the planner's tests: the embedded sim configuration and
// an in-memory merge of simulated scans (merge_carcass_scan, as ScanMerger,
// without the files).
#include <vector>

#include "algo/cloud/merge.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "algo/plan/planner.hpp"
#include "app/planning/plan_params_from_config.hpp"
#include "config/loader.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_set.hpp"

namespace ovicut::test {

inline const config::CellConfig& sim_config() {
  static const config::CellConfig cfg = config::load_embedded_sim();
  return cfg;
}

// Merges a ScanSet with a calibration X, Y into grid; returns points in.
inline std::size_t merge_set(const config::CellConfig& cfg, const sim::ScanSet& set, const Pose& X, const Pose& Y,
                             cloud::VoxelGrid& grid) {
  grid.clear();
  cloud::MergeCounts counts;
  cloud::CropSet crop;
  app::crop_set_from_config(cfg, crop);
  for (std::size_t i = 0; i < set.clouds.size(); ++i)
    cloud::merge_carcass_scan(Y, set.flange[i], X, crop, set.clouds[i].points(), grid, counts);
  return counts.in;
}

// Each scan's scanner pose in {O2} (Y^-1 A_i X), as the plan worker gives
// them to the planner for the tip check (tip_visibility.hpp).
inline std::vector<Pose> scanner_poses(const sim::ScanSet& set, const Pose& X, const Pose& Y) {
  std::vector<Pose> out;
  for (const Pose& A : set.flange) out.push_back(cloud::scan_to_base(Y, A, X));
  return out;
}

// The same with the true X and Y of the sim.
inline std::size_t merge_set(const config::CellConfig& cfg, const sim::ScanSet& set, cloud::VoxelGrid& grid) {
  return merge_set(cfg, set, cfg.sim.true_X, cfg.sim.true_Y, grid);
}

}  // namespace ovicut::test
