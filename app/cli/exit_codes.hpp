#pragma once
// Exit status of every ovicut command (docs/cli.md).
#include <stdexcept>
#include <string>

namespace ovicut::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,          // the job ran and failed: plan refused, solve degenerate, carcass aborted
  kExitBadInput = 2,        // usage, configuration or input file refused
  kExitNotImplemented = 3,  // the subcommand is not built yet
  kExitEnvironment = 4,     // the world said no: port in use, peer unreachable, no controller running
};

// Thrown by a command (start-up and command-line code only, never the cycle)
// for refused input. what() is the whole line: "FILE:LINE: what" etc.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown for a failure of the environment (exit 4).
struct EnvironmentError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ovicut::cli
