#pragma once
// One carcass's scans as the cell would take them (spec cell.md, step 3):
// for each configured scan pose i (commanded flange pose A_i in {O1}) the
// robot stands at A_i (optionally off by a small random error, as a real arm
// stands), reports where it stands (flange[i]), and the scanner at
// T_O2_S = inverse(sim.true_Y) * A_i * sim.true_X renders the carcass.
#include <cstdint>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"

namespace ovicut::sim {

struct ScanSet {
  std::vector<cloud::PointCloud> clouds;  // in {S}, one per pose, each reserved to capacity.max_points_per_scan
  std::vector<Pose> flange;               // A_i reported ({O1} -> {E1})
  std::vector<std::string> names;         // "area<k>_scan<j>" (no extension; the writer adds it)
};

// How far the arm stands from its commanded pose (per axis, uniform within
// +-; 0 = exactly commanded). The reported flange pose is where it stands.
struct StandError {
  double position_mm = 0;
  double rotation_deg = 0;
};

// Fills out (reusing its reserved clouds: a second carcass allocates
// nothing new). Errors: more poses than capacity.max_scans, no poses, or a
// scan over capacity.max_points_per_scan ("scan area2_scan3: ...").
// Renders the scans on two threads; the result does not depend on it.
Expected<void, std::string> simulate_scans(const config::CellConfig& cfg, const CarcassModel& carcass,
                                           std::uint64_t seed, ScanSet& out, const StandError& stand = {});

// The scanner pose in {O2} for a flange pose A: inverse(Y) * A * X.
Pose scanner_in_O2(const config::SimConfig& sim, const Pose& A);

}  // namespace ovicut::sim
