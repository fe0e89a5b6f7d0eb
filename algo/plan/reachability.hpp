#pragma once
// Reachability of a cut (cutting-scheme.md "Waypoints"): every waypoint's
// flange target W * U^-1 through the cutting robot's inverse kinematics
// (algo/kinematics/opw.hpp) inside its joint limits, with ONE IK branch held
// along the cut, approach and retract included (no shoulder, elbow or wrist
// flip inside a cut), and the joints moving continuously: no axis turns more
// than 90 deg between neighbouring poses, and an axis never jumps a turn to
// stay inside its limits (axes 4 and 6 may wind past 180 deg round a hind
// leg). Starts are tried nearest-first from the seed (the previous cut's last
// joints, or the park position): every branch, with axes 4 and 6 on each of
// their in-limit turns.
// On success the cut's joints and branch are filled in; otherwise the error
// names the cut and the first waypoint the best start could not reach.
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
