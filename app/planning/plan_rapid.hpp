#pragma once
// The plan as an ABB RAPID module (--rapid): tooldata tCutter from the
// cutter's tool frame {U} in {E2} (cfg.cutter.tool), wobjdata wCell = the
// cutting robot's base {O2}, one robtarget per waypoint (quaternion scalar
// first, robconf [cf1, cf4, cf6, cfx] from the IK solution and the branch
// held along the cut, kin::robconf), plus the approach, retract and transit
// via-points; MoveL with speeddata vCut (cfg.cut_robot.speed_mm_s) and
// zonedata zCut (cfg.cut_robot.zone_mm), fine points at each cut's first and
// last waypoint. The robot link's signals (docs/robot-link.md): doPathStarted
// is set on reaching the first waypoint and reset at the last; doPathDone is
// reset at the start and set at the end of every cut. Transit moves run with
// configuration monitoring off (ConfL \Off): their robconf is the next cut's.
#include <string>

#include "algo/base/pose.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::app {

struct RapidOptions {
  Pose tool;  // {U} in {E2}
  double speed_mm_s = 250;
  int zone_mm = 1;
  double tool_mass_kg = 10;  // tooldata load (not in the configuration: a placeholder to adjust)
  std::string module = "OvicutPlan";
};

std::string plan_rapid_text(const plan::Plan& plan, const RapidOptions& o);

}  // namespace ovicut::app
