#pragma once
// plan.json (spec interfaces.md "Cut plan"): frame, units, landmarks, the
// cuts in id order 1..7 (plane point/normal, approach, waypoints p + q,
// retract), points_in, points_used, plan_time_ms. Extra keys (allowed by the
// spec): landmarks.centre, landmarks.foreleg_tips, landmarks.body_width_cut4,
// landmarks.facing_deg; per cut "branch" (IK branch held, opw.hpp), "parts",
// "via" (transit poses before the approach); per waypoint "tcp" (the TCP
// target, p pushed in by the cut depth) and "joints_deg"; top-level "order".
// p, tcp in mm (3 decimals); q unit quaternion, scalar first (w, x, y, z).
#include <string>

#include "algo/plan/plan_types.hpp"

namespace ovicut::app {

std::string plan_json_text(const plan::Plan& plan, double plan_time_ms);

}  // namespace ovicut::app
