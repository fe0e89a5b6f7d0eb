#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"

namespace ovicut::cli {
// Placeholder until issue 6 fills this subcommand.
int run_run(const config::CellConfig&, const RunOptions&) {
  std::cerr << "ovicut run: not implemented yet (issue 6)\n";
  return kExitNotImplemented;
}
}  // namespace ovicut::cli
