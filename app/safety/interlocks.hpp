#pragma once
// The interlock table of spec cell.md (I1-I9, C1) as one explicit table.
//
// ovicut is not the safety system; these rules keep it from ever asking for
// what the safety system would have to stop. Every output the cell would
// write (a robot motion command, a solenoid, the cutter coil) is turned into
// a Request and checked against the table with the inputs as the cell knows
// them this cycle; a request that breaks a rule is refused, never reaches
// the bus, and the rule's id is returned for the alarm. Stopping (robot Stop,
// solenoids off, cutter off) is always allowed and never checked.
//
// Pure and allocation-free: a table of function pointers over a plain
// snapshot, so tests can drive every rule with every combination of inputs.
#include <cstdint>

namespace ovicut::app {

enum class Mode : std::uint8_t { Production, Calibration };
enum class Robot : std::uint8_t { Scanning = 1, Cutting = 2 };

// What the cell knows this cycle. Unknown is never safe: a field is true only
// when its input is valid and says so.
struct InterlockInputs {
  Mode mode = Mode::Production;
  bool terminal_ok = false;  // valve terminal reachable, inputs fresh
  bool estop_ok = false;     // E-stop chain healthy (debounced and raw)
  bool guard_ok = false;     // guard closed, light curtain clear
  bool carcass_present = false;
  bool clamps_closed = false;      // both clamps Closed (switches confirmed)
  bool clamps_open = false;        // both clamps Open
  bool clamp_pressure_ok = false;  // both clamp pressures at or above the minimum
  bool supply_ok = false;          // supply pressure at or above the minimum
  bool clamp_switches_ok = false;  // no clamp reports both switches on or a switch lost
  bool clamped = false;            // the cycle is in a clamped phase (scanning or cutting)
  bool scan_link_ok = false;       // heartbeat of the scanning robot present
  bool cut_link_ok = false;
  bool scan_parked = false;  // scanning robot reads in its safe zone, standing still
  bool cut_parked = false;
  bool scan_moving = false;
  bool cut_moving = false;
  bool fresh_scan = false;     // this carcass was scanned since the last abort/restart (I8)
  bool in_cut_window = false;  // the cycle is between a cut's approach and its retract (I9)
  bool cutter_fault = false;
};

enum class RequestKind : std::uint8_t {
  RobotMotion,    // a robot command that moves it (scan/calib pose, path, park, sterilise)
  CutPath,        // the cutting robot runs a cut (approach to retract)
  ClampClose,     // a close solenoid on
  ClampOpen,      // an open solenoid on
  BothSolenoids,  // both solenoids of one valve on at once
  CutterOn,
};

struct Request {
  RequestKind kind = RequestKind::RobotMotion;
  Robot robot = Robot::Scanning;  // for RobotMotion / CutPath
  bool toward_safe_zone = false;  // a Park: moving into the safe zone, not out of it
};

struct InterlockRule {
  const char* id;    // "I1" .. "I9", "C1"
  const char* text;  // the rule, as in cell.md
  // Whether the rule speaks to this request in this mode.
  bool (*applies)(const Request&, const InterlockInputs&);
  // Whether the request is allowed by the rule.
  bool (*holds)(const Request&, const InterlockInputs&);
};

// The table, in the order of cell.md.
const InterlockRule* interlock_table(int* count);

// The first rule the request breaks, or nullptr when it is allowed.
const InterlockRule* check(const Request& r, const InterlockInputs& in);

// I6/I7: conditions under which both robots and the cutter must be stopped
// and the cell held, whatever it is doing. Returns the rule id, or nullptr.
const InterlockRule* must_stop(const InterlockInputs& in);

}  // namespace ovicut::app
