#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"

namespace ovicut::cli {
// Placeholder until issue 5 fills this subcommand.
int run_plan(const config::CellConfig&, const PlanOptions&) {
  std::cerr << "ovicut plan: not implemented yet (issue 5)\n";
  return kExitNotImplemented;
}
}  // namespace ovicut::cli
