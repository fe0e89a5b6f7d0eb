// `ovicut sim-valve-terminal --port P [--fault NAME]`: the valve-terminal
// simulator alone, a Modbus TCP server on 127.0.0.1 with the configured map,
// until SIGINT or SIGTERM. Prints one line on stdout once it listens
// (port 0: the port the kernel chose). Exit: 0 after a signal, 2 for an
// unknown fault or a port outside 0..65535, 4 when it cannot listen.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "app/cli/stop_signals.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "sim/valve_terminal/faults.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"

namespace ovicut::cli {
namespace {
std::string fault_list() {
  std::string s;
  for (const char* n : sim::fault_names()) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}
}  // namespace

int run_sim_valve_terminal(const config::CellConfig& cfg, const SimValveTerminalOptions& o) {
  if (o.fault == "list") {
    for (const char* n : sim::fault_names()) std::printf("%s\n", n);
    return kExitOk;
  }
  std::optional<sim::VtFault> fault;
  if (!o.fault.empty() && o.fault != "none") {
    fault = sim::fault_from_name(o.fault);
    if (!fault) {
      std::fprintf(stderr, "sim-valve-terminal: --fault: unknown fault '%s'; known faults: %s\n", o.fault.c_str(),
                   fault_list().c_str());
      return kExitBadInput;
    }
  }
  if (o.port < 0 || o.port > 65535) {
    std::fprintf(stderr, "sim-valve-terminal: --port: %d is outside 0..65535\n", o.port);
    return kExitBadInput;
  }

  const StopSignals stop;  // before the server's threads exist (stop_signals.hpp)

  sim::VtServerOptions so;
  so.port = static_cast<std::uint16_t>(o.port);
  sim::VtModelParams params;
  params.carcass_id_register = cfg.carcass_id.register_address;
  int rc = kExitOk;
  {
    sim::ValveTerminalServer server(cfg.valve_terminal.map, so, params);
    if (fault) server.with_model([&](sim::ValveTerminalModel& m) { m.inject(*fault, 0); });
    auto port = server.start();
    if (!port) {
      std::fprintf(stderr, "sim-valve-terminal: cannot listen on 127.0.0.1:%d: %s\n", o.port,
                   std::strerror(port.error()));
      rc = kExitEnvironment;
    } else {
      std::printf("sim-valve-terminal: listening on 127.0.0.1:%u (fault %s)\n", static_cast<unsigned>(*port),
                  fault ? sim::to_string(*fault) : "none");
      std::fflush(stdout);
      stop.wait();
      server.stop();
    }
  }
  return rc;
}

}  // namespace ovicut::cli
