#pragma once
// What the plan needs seen, on one carcass (docs/cell.md, "Scan pose
// design"): surface points with their outward normals and how many of the
// chosen poses must see each at the planner's density. Taken from the plan
// the real planner makes from the reference scans (the paper's 5 x 5 poses):
//   - every waypoint of the seven cuts (the slabs around their contours and
//     cut 2 on the flank), one view each;
//   - the landmark regions, from the planner's filtered cloud in cells of
//     cell_mm: the neck end (within 20 mm of z_neck, inside the centre
//     radius), landmark_views views each; the hind legs' ends (within 20 mm
//     of z_hindleg: the rims of flat cut faces seen from below, grazing),
//     hind_views each; each foreleg tip (within 30 mm), tip_views
//     views each (the tip is a small sphere seen at grazing angles: a hole
//     in the one scan that sees it moves it);
//   - the middle third of the height (the centre line's area-weighted
//     centroid), in cells of 2 x cell_mm, one view.
// Each target is moved onto the model's surface (one projection step).
#include <cstdint>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "algo/cloud/crop.hpp"
#include "algo/plan/plan_params.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"

namespace ovicut::sim {

enum class TargetKind { Cut, Neck, Hindleg, ForelegTip, Centre };
inline constexpr std::size_t kTargetKinds = 5;
const char* target_kind_name(TargetKind k);

struct CoverageTarget {
  Vec3 p, n;  // on the surface, outward unit normal, {O2}
  TargetKind kind = TargetKind::Cut;
  int cut = 0;    // 1..7 for TargetKind::Cut
  int views = 1;  // how many chosen poses must see it
  // The largest point spacing on the surface a view of it counts at
  // (visibility.hpp): the design's limit, or where the reference poses saw
  // it only more sparsely, ref_factor x the reference's best spacing.
  double max_spacing_mm = 4.0;
};

struct TargetOptions {
  double cell_mm = 10;
  int landmark_views = 1;
  int hind_views = 1;
  // z_hindleg is the highest sample: on the rim of a flat cut face seen
  // from below, the samples' spacing there is how far below the rim the
  // highest can fall, so these targets need a finer one (no relaxation).
  double hind_spacing_mm = 0;  // 0: as the other targets
  int tip_views = 2;
};

// cfg.scan.poses are the reference poses. Error: the reference plan refused.
Expected<std::vector<CoverageTarget>, std::string> coverage_targets(const config::CellConfig& cfg,
                                                                    const plan::PlanParams& prm,
                                                                    const cloud::CropSet& crop,
                                                                    const CarcassModel& carcass, std::uint64_t seed,
                                                                    const TargetOptions& o = {});

}  // namespace ovicut::sim
