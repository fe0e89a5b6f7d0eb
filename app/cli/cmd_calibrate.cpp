#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"

namespace ovicut::cli {
// Placeholder until issue 3 fills this subcommand.
int run_calibrate(const config::CellConfig&, const CalibrateOptions&) {
  std::cerr << "ovicut calibrate: not implemented yet (issue 3)\n";
  return kExitNotImplemented;
}
}  // namespace ovicut::cli
