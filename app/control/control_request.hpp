#pragma once
// The operator commands of spec cell.md / interfaces.md, as the control
// server hands them to the cycle.
#include <cstdint>
#include <string_view>

namespace ovicut::app {

enum class ControlCommand : std::uint8_t { Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear };
inline constexpr int kControlCommandCount = 9;

struct ControlRequest {
  std::uint32_t id = 0;  // pass it back to ControlServer::reply(); never 0
  ControlCommand command = ControlCommand::Stop;
};

// "Reset", "Start", ... (the spelling of the spec).
const char* control_command_name(ControlCommand c);
// Case-insensitive; surrounding blanks ignored. False if not a command.
bool parse_control_command(std::string_view s, ControlCommand& out);

}  // namespace ovicut::app
