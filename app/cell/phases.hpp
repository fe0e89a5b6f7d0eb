#pragma once
// The carcass cycle of spec cell.md as phases inside the Execute state.
#include <cstdint>

namespace ovicut::app {

enum class Phase : std::uint8_t {
  None,         // not in a carcass cycle
  WaitCarcass,  // carcass present, guard closed, E-stop healthy, robots parked
  Identify,     // take the carcass id
  Clamp,        // close both clamps, confirm switches and pressure
  ScanMove,     // scanning robot to scan pose k
  ScanSettle,   // hold still (the paper: 2 s), take the reported flange pose
  ScanAcquire,  // one cloud
  ScanPark,     // scanning robot to its safe zone
  Plan,         // merge and plan, off the cycle's thread
  CutTransit,   // cutting robot from park or the last retract to the approach (cutter off)
  CutSpinUp,    // cutter on at the approach, wait for its running signal
  CutRun,       // approach -> waypoints -> retract
  CutSpinDown,  // cutter off at the retract
  CutterPark,   // cutting robot to its safe zone
  Sterilise,    // blade in the steriliser at the park position
  Unclamp,      // open both clamps: the carcass's cycle ends when they are open
  Release,      // the carcass moves on
  Recover,      // after Unhold: robots parked, then scan again
};
inline constexpr int kPhaseCount = 18;

const char* to_string(Phase p);
// The coarse name of cell.md's cycle (carcass_id, clamp, scan, plan, cut, park,
// sterilise, unclamp), used in the journal and on the terminal.
const char* cycle_step(Phase p);

}  // namespace ovicut::app
