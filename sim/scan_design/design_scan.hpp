#pragma once
// The scan pose design (`ovicut design-scan`, docs/cell.md "Scan pose
// design"): the fewest candidate poses (candidate_poses.hpp) that see every
// coverage target (coverage_targets.hpp) at the planner's density
// (visibility.hpp) on carcasses across the size envelope of the carcass
// model, chosen by greedy set multicover (set_cover.hpp), then ordered for
// a short tour of the scanning robot from its park position (nearest
// neighbour, then 2-opt, in synchronised joint-move time at the configured
// joint speeds).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/cloud/crop.hpp"
#include "algo/plan/plan_params.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/scan_design/candidate_poses.hpp"
#include "sim/scan_design/coverage_targets.hpp"
#include "sim/scan_design/visibility.hpp"

namespace ovicut::sim {

// Carcasses at the corners of the size envelope: from `pool` random
// carcasses of each family (seeds first_seed..), the tallest, the shortest,
// the widest, the narrowest, the highest hind legs, the lowest neck end,
// the most yawed either way, the nearest and farthest and the lowest-y and
// highest-y centre lines; at most per_family of them, in that order.
struct EnvelopeCarcass {
  int family = 1;
  std::uint64_t seed = 0;
  std::string why;  // "tallest", ...
};
std::vector<EnvelopeCarcass> envelope_carcasses(int per_family, std::uint64_t first_seed, int pool = 200);
CarcassModel make_carcass(const EnvelopeCarcass& e);

struct DesignOptions {
  int per_family = 6;                // envelope carcasses per shape family
  std::uint64_t first_seed = 20000;  // held apart from the tests' seeds
  CandidateGrid grid;
  KeepOut keep_out;
  TargetOptions targets;
  // A view counts where its point spacing on the surface is at most
  // max_spacing_mm, or reference_factor x the best the reference poses
  // give there where that is larger (a grazing flank the 5 x 5 saw only
  // sparsely need not be seen better).
  double max_spacing_mm = 6.0;
  double reference_factor = 1.5;
  // The greedy stops when the best next pose adds fewer target-views than
  // this (1: a full cover; larger trades a few rare targets for poses, and
  // the coverage test says whether the plans still hold).
  std::size_t min_gain = 1;
};

struct DesignStats {
  CandidateCounts candidates;
  int usable_candidates = 0;
  std::vector<EnvelopeCarcass> carcasses;
  std::size_t targets = 0, target_views = 0;
  std::size_t shortfall = 0, unmet_targets = 0;  // views left unseen (no candidate gives them, or below min_gain)
  std::vector<std::string> chosen_labels;        // in visiting order
  double tour_s = 0;                             // park -> poses -> park: joint-move time (s) or distance (rad)
  bool tour_timed = false;
  std::vector<std::size_t> gains;  // element-views each pose added, in the greedy's order
  // per TargetKind: targets, and those with a view left unseen
  std::array<std::size_t, kTargetKinds> kind_targets{}, kind_unmet{};
};

struct Design {
  std::vector<config::ScanPose> poses;  // visiting order; area = height level (top first), index in turn
  DesignStats stats;
};

// cfg.scan.poses: the reference poses the targets' plans are made from (the
// paper's 5 x 5, sim::design_scan_poses). Error: a reference plan refused,
// no usable candidate, or more poses than capacity.max_scans.
Expected<Design, std::string> design_scan(const config::CellConfig& cfg, const plan::PlanParams& prm,
                                          const cloud::CropSet& crop, const DesignOptions& o);

// The TOML written by `ovicut design-scan`: a comment block with what was
// designed and the `[[scan.poses]]` tables.
std::string design_toml(const Design& d, const DesignOptions& o);

}  // namespace ovicut::sim
