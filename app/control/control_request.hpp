#pragma once
// The operator commands of spec cell.md / interfaces.md, as the control
// server hands them to the cycle.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ovicut::app {

// The nine PackML commands in the cell's order (to_cell_command), then
// Acknowledge: the operator has seen an active alarm (it stays active until
// its cause is gone and Reset, Clear or Unhold clears it; docs/hmi.md).
enum class ControlCommand : std::uint8_t {
  Reset,
  Start,
  Stop,
  Hold,
  Unhold,
  Suspend,
  Unsuspend,
  Abort,
  Clear,
  Acknowledge,
  Calibrate,            // the next Start runs the calibration mode (docs/cli.md)
  CalibrationRollback,  // back to calib.json.previous, checked first
};
inline constexpr int kControlCommandCount = 12;

inline constexpr std::size_t kControlSourceSize = 48;
inline constexpr std::size_t kControlAlarmSize = 32;

struct ControlRequest {
  std::uint32_t id = 0;  // pass it back to ControlServer::reply(); never 0
  ControlCommand command = ControlCommand::Stop;
  char alarm[kControlAlarmSize] = {};    // Acknowledge: the alarm's code, e.g. "PRESSURE_LOW"
  char source[kControlSourceSize] = {};  // who sent it: "ctl", or "hmi 10.0.0.7:51234" (journaled)
};

// "Reset", "Start", ... (the spelling of the spec).
const char* control_command_name(ControlCommand c);
// Case-insensitive; surrounding blanks ignored. False if not a command.
bool parse_control_command(std::string_view s, ControlCommand& out);

// One request line of the control socket (docs/services.md):
//   COMMAND [ALARM_CODE] [from SOURCE]
// ALARM_CODE only, and required, after Acknowledge; SOURCE (the rest of the
// line, at most 47 bytes) names the sender for the journal, "ctl" when absent.
// Fills command, alarm and source (not id). False for anything else. No
// allocation (the control server's loop).
bool parse_control_line(std::string_view line, ControlRequest& out);

}  // namespace ovicut::app
