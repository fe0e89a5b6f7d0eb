#pragma once
// Does a scanner pose see a target at the planner's density? The scanner
// model's rules (sim/scanner/scanner_model.hpp) for one ray: inside the
// field of view, within the range, facing the scanner below the largest
// incidence, not occluded (the ray's first hit is the target); and the
// density: the spacing of the scanner's points on the surface there,
// step x distance / cos(incidence), at most the target's max_spacing_mm.
#include "algo/base/pose.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/scan_design/coverage_targets.hpp"

namespace ovicut::sim {

struct ViewCheck {
  config::ScannerConfig scanner;
  config::SimConfig sim;
};

// The spacing of the view's points on the surface at the target, mm;
// +infinity where the pose does not see it.
double view_spacing(const ViewCheck& v, const CarcassModel& carcass, const Pose& T_O2_S, const CoverageTarget& t);
bool sees(const ViewCheck& v, const CarcassModel& carcass, const Pose& T_O2_S, const CoverageTarget& t);

}  // namespace ovicut::sim
