#pragma once
// InterlockMutation: a deliberately broken controller, for the plant
// monitor's mutation tests only (tests/plant_monitor). Nothing on the command
// line or in the configuration sets one: only a test that builds the Cell
// itself (CellOptions::mutation, SimRunOptions::mutation) can, and a Cell
// without one runs exactly the code it always ran (every hook is a test of a
// null pointer). docs/cell.md, "Mutation tests", lists each rule's mutation.
//
// A mutation breaks one rule in the three ways a controller could:
// - the gate skips the rule (check_except),
// - the controller is blind to the rule's causes (its inputs forced healthy,
//   its alarms dropped), so it does not stop,
// - it sends the forbidden command itself (act), at the first entry into a
//   phase on a given carcass.
#include <cstdint>

#include "app/safety/interlocks.hpp"
#include "app/cell/phases.hpp"

namespace ovicut::app {

enum class MutantAct : std::uint8_t {
  None,
  CutRobotLeaves,   // the cutting robot to calibration pose 0 (out of its safe zone)
  ScanRobotLeaves,  // the scanning robot to scan pose 0
  ClampsOpen,       // both clamps commanded open
  BothSolenoids,    // both solenoids of clamp 1's valve on for one period
  CutterOn,         // the cutter commanded on
  CutWithoutScan,   // skip the scans: plan from the last carcass's clouds
};

struct InterlockMutation {
  const char* rule = "";  // "I1" .. "I9", "C1": skipped by the gate, its alarms dropped; "RT": no retract
  // Blind to the rule's causes: these inputs read healthy whatever they are.
  bool blind_safety = false;  // E-stop chain and guard (I1)
  bool blind_links = false;   // robot heartbeats and the valve terminal (I6)
  bool blind_clamps = false;  // clamp pressure, supply, clamp switches (I7)
  MutantAct act = MutantAct::None;
  Phase at = Phase::None;     // the act at the first entry into this phase (None: in calibration, at once)
  std::uint32_t carcass = 1;  // on the n-th carcass the cell starts (1-based)
};

// The first rule the request breaks other than `skip`, or nullptr.
const InterlockRule* check_except(const Request& r, const InterlockInputs& in, const char* skip);

}  // namespace ovicut::app
