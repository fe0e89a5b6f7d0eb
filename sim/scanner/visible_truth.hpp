#pragma once
// The landmarks measured by the spec's definitions (cutting-scheme.md) on
// what the configured scans actually see of a carcass, free of noise, strays
// and holes, at a fine point spacing: the check that CarcassModel::truth()
// (computed from the shape) is what a perfect planner would find.
//   - points of all scans merged in {O2}, averaged per 2 mm voxel;
//   - centre line through the centroid of the voxels in the middle third of
//     the height (between the lowest and highest point);
//   - z_neck: lowest point within cutting.centre_radius_mm of it;
//   - foreleg tips: on each side of the centre line (the carcass's own y,
//     turned by its yaw), the point below mid height farthest from it;
//   - z_hindleg: highest point; body width: y-extent of the points within
//     cutting.slab_mm of cut 4's height (ratio 0.5).
// Slow (seconds): for tests, not the cycle.
#include <cstddef>
#include <string>

#include "algo/base/expected.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"

namespace ovicut::sim {

struct VisibleTruth {
  CarcassTruth truth;
  std::size_t points = 0;  // merged points rendered
};

Expected<VisibleTruth, std::string> visible_truth(const config::CellConfig& cfg, const CarcassModel& carcass,
                                                  double spacing_mm = 1.0);

}  // namespace ovicut::sim
