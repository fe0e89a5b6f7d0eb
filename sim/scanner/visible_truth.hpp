#pragma once
// The landmarks by the spec's definitions (cutting-scheme.md) on what the
// configured scans actually see of a carcass, free of noise, strays and
// holes, at a fine point spacing: the truth the planner is measured
// against. It shares no code with the planner (algo/plan, algo/cloud):
//   - every scan rendered noise-free at spacing_mm, merged in {O2};
//   - area: each rendered point stands for its pixel's footprint on the
//     surface (distance^2 x the pixel's solid angle / cos(incidence), the
//     model's normal), divided by the number of scans that see that spot (each
//     tested as the scanner renders: field of view, range, incidence, first
//     hit of the ray); so each patch of what the scans see counts once by
//     its area however many scans saw it, without cells (a cell grid counts
//     its boundary cells whole and moved the centre line by 0.4 mm);
//   - centre line: the area-weighted centroid (x, y) of the points in the
//     middle third of the height (between the lowest and the highest point);
//   - z_neck: the lowest point within cutting.centre_radius_mm of it;
//   - foreleg tips: on each side (the carcass's own y, turned by its yaw),
//     below half the height, the largest horizontal distance d_max from the
//     centre line, then the area-weighted centroid of the points with
//     d >= d_max - 5 mm;
//   - z_hindleg: the highest point; body width: y-extent of the points
//     within cutting.slab_mm of cut 4's height (ratio 0.5);
//   - the six cut planes' heights by the cutting ratios, and the visible
//     surface each plane crosses (points within kTruthSlabMm of it): what
//     a cut path must cover from edge to edge.
// Slow (seconds): for tests, not the cycle.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"

namespace ovicut::sim {

inline constexpr std::size_t kTruthPlaneCount = 6;  // cuts 1, 3, 4, 5, 6, 7 (cut 2 is not a plane)

struct VisibleTruth {
  CarcassTruth truth;
  std::size_t points = 0;                                     // merged points rendered
  std::array<double, kTruthPlaneCount> cut_z{};               // cuts 1, 3..7: the true plane heights
  std::array<std::vector<Vec3>, kTruthPlaneCount> cut_slabs;  // visible surface on each plane
};

inline constexpr double kTruthTipBandMm = 5.0;
inline constexpr double kTruthSlabMm = 0.5;

Expected<VisibleTruth, std::string> visible_truth(const config::CellConfig& cfg, const CarcassModel& carcass,
                                                  double spacing_mm = 1.25);

}  // namespace ovicut::sim
