#pragma once
// Reachability of a cut (cutting-scheme.md "Waypoints"): every waypoint's
// flange target W * U^-1 through the cutting robot's inverse kinematics
// (algo/kinematics/opw.hpp) inside its joint limits, with ONE IK branch held
// along the cut, approach and retract included (no shoulder, elbow or wrist
// flip inside a cut). Branches are tried nearest-first from the seed (the
// previous cut's last joints, or the park position); each axis follows its
// 360-degree equivalent nearest the previous waypoint.
// On success the cut's joints and branch are filled in; otherwise the error
// names the cut and the first waypoint the best branch could not reach.
#include "algo/base/expected.hpp"
#include "algo/plan/plan_params.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::plan {

Expected<void, PlanError> check_reach(Cut& cut, const PlanParams& prm, Joints& seed);

// The via-points of the move into `cut` (cut.via), in order from seed: each
// the in-limit IK solution nearest the previous one (a move between cuts may
// change branch). Fills each via's joints; the error names the cut and the
// via-point.
Expected<void, PlanError> check_transit(Cut& cut, const PlanParams& prm, Joints& seed);

}  // namespace ovicut::plan
