#pragma once
// The controller of a real cell: the robot links over SocketCAN or UDP, the
// valve terminal over Modbus on its own I/O thread, a fixed-period control
// cycle on the calling thread, operator commands from `ovicut ctl` over a UNIX
// socket, the status file, the systemd watchdog fed by the cycle. `ovicut run`
// is this plus signal handling.
#include <atomic>
#include <cstdint>
#include <string>

#include "config/cell_config.hpp"

namespace ovicut::app {

struct ControllerOptions {
  bool calibrate = false;  // the first Start runs the calibration mode (C1), then production
  std::string hmi_listen;  // HOST:PORT of the web HMI instead of [hmi] listen (docs/hmi.md)
};

struct ControllerSummary {
  std::uint64_t periods = 0;
  std::uint64_t overruns = 0;
};

// Runs until `stop` becomes true, then stops both robots and the cutter and
// leaves the clamps as they are (bistable valves hold). Throws StartupError
// (app/runtime/startup_error.hpp) when a transport, the journal, the status
// file or the control socket cannot be opened; never once the cycle runs.
ControllerSummary run_realtime_controller(const config::CellConfig& cfg, const ControllerOptions& o,
                                          const std::atomic<bool>& stop);

}  // namespace ovicut::app
