// Test-only entry point for the mbpoll script while app/cli/cli.cpp does not
// yet dispatch `sim-valve-terminal`: `ovicut_sim_vt_testmain sim-valve-terminal
// --port P [--fault NAME]` with the built-in default configuration.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/cli/commands.hpp"

int main(int argc, char** argv) {
  ovicut::cli::SimValveTerminalOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "sim-valve-terminal") continue;
    if (a == "--port" && i + 1 < argc) {
      o.port = std::atoi(argv[++i]);
    } else if (a == "--fault" && i + 1 < argc) {
      o.fault = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s sim-valve-terminal --port P [--fault NAME]\n", argv[0]);
      return 2;
    }
  }
  return ovicut::cli::run_sim_valve_terminal(ovicut::config::CellConfig{}, o);
}
