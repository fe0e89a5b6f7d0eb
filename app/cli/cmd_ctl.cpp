#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"

namespace ovicut::cli {
// Placeholder until issue 6 fills this subcommand.
int run_ctl(const config::CellConfig&, const CtlOptions&) {
  std::cerr << "ovicut ctl: not implemented yet (issue 6)\n";
  return kExitNotImplemented;
}
}  // namespace ovicut::cli
