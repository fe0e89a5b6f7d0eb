#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"

namespace ovicut::cli {
// Placeholder until issue 4 fills this subcommand.
int run_sim_valve_terminal(const config::CellConfig&, const SimValveTerminalOptions&) {
  std::cerr << "ovicut sim-valve-terminal: not implemented yet (issue 4)\n";
  return kExitNotImplemented;
}
}  // namespace ovicut::cli
