#pragma once
// The machine states and commands of PackML (ISA-TR88.00.02), spec cell.md.
// Pure: the transition function says where a command leads from a state,
// and where an acting state ("-ing") goes when its work is done (state
// complete, SC). The cell decides when its acting states are complete.
//
// Commands from operators (ctl) and from the cell itself (Hold on a
// recoverable fault, Abort on E-stop, Suspend with no carcass) go through the
// same table, so an operator can never reach a state the table does not allow.
#include <cstdint>
#include <optional>

namespace ovicut::app {

enum class State : std::uint8_t {
  Stopped,
  Resetting,
  Idle,
  Starting,
  Execute,
  Completing,
  Complete,
  Holding,
  Held,
  Unholding,
  Suspending,
  Suspended,
  Unsuspending,
  Stopping,
  Aborting,
  Aborted,
  Clearing,
};
inline constexpr int kStateCount = 17;

enum class Command : std::uint8_t { Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear };
inline constexpr int kCommandCount = 9;

const char* to_string(State s);
const char* to_string(Command c);
std::optional<Command> command_from_string(const char* name);  // case-insensitive

// The state a command leads to, or nullopt when the command is not allowed in `s`.
std::optional<State> after_command(State s, Command c);

// An acting state's successor once its work is done; nullopt for a waiting state.
std::optional<State> after_complete(State s);

// Acting states do work and complete by themselves; the others wait for a command.
bool is_acting(State s);

// States in which robots may be commanded to move for production
// (Execute and the acting states leading into or out of it do not count:
// only Execute runs the carcass cycle).
inline bool runs_cycle(State s) { return s == State::Execute; }

// Calibrate and CalibrationRollback (docs/cli.md) are taken only while nothing
// runs: they prepare the next Start or swap calib.json, never a cycle under way.
inline bool accepts_calibration_request(State s) {
  return s == State::Stopped || s == State::Idle || s == State::Complete;
}

}  // namespace ovicut::app
