// ovicut run --config cell.toml: the controller on real hardware
// (app/runtime/realtime_controller.hpp) until SIGINT or SIGTERM, which stop
// both robots and the cutter and leave the clamps as they are.
#include <signal.h>

#include <atomic>
#include <cstdio>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/runtime/realtime_controller.hpp"
#include "app/runtime/startup_error.hpp"

namespace ovicut::cli {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

}  // namespace

int run_run(const config::CellConfig& cfg, const RunOptions& o) {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  app::ControllerOptions co;
  co.calibrate = o.calibrate;
  co.hmi_listen = o.hmi;
  app::ControllerSummary sum;
  try {
    sum = app::run_realtime_controller(cfg, co, g_stop);
  } catch (const app::StartupError& e) {
    throw EnvironmentError(e.what());
  }
  std::fprintf(stderr, "ovicut run: stopped (%llu control periods, %llu overruns)\n",
               static_cast<unsigned long long>(sum.periods), static_cast<unsigned long long>(sum.overruns));
  return kExitOk;
}

}  // namespace ovicut::cli
