// ovicut run --config cell.toml: the controller on real hardware. The robot
// links over SocketCAN or UDP, the valve terminal over Modbus TCP or RTU on
// its own I/O thread, a fixed-period control cycle on this thread, operator
// commands from `ovicut ctl` over a UNIX socket, the status file for the HMI,
// the systemd watchdog fed by the cycle. SIGINT/SIGTERM stop both robots and
// the cutter and leave the clamps as they are (bistable valves hold).
#include <signal.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli/commands.hpp"
#include "app/core/realtime/memory_lock.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/core/calib_files/calib_json.hpp"
#include "app/core/cell/cell_journal.hpp"
#include "app/core/cell/cell_status.hpp"
#include "app/core/control/control_server.hpp"
#include "app/core/journal/journal_reader.hpp"
#include "app/core/planning/plan_worker.hpp"
#include "app/core/status/status_file_writer.hpp"
#include "app/core/status/status_publisher.hpp"
#include "app/core/systemd/sd_notify.hpp"
#include "drivers/scanner_link/scanner_link_options.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "hal/linux/socketcan_bus.hpp"
#include "hal/linux/udp_can_bus.hpp"

namespace ovicut::cli {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// The real scanner is reached through its vendor's SDK, which this build does
// not have: every trigger fails, so the cell holds with SCAN_FAILED rather than
// cutting blind (docs/cell.md).
class UnavailableScanner final : public hal::Scanner {
 public:
  bool trigger(cloud::PointCloud&) override {
    state_ = hal::ScanState::Failed;
    return true;
  }
  bool trigger_target() override {
    state_ = hal::ScanState::Failed;
    return true;
  }
  hal::ScanState poll() override { return state_; }
  [[nodiscard]] Pose target() const override { return Pose{}; }
  void acknowledge() override { state_ = hal::ScanState::Idle; }

 private:
  hal::ScanState state_ = hal::ScanState::Idle;
};

class NullObserver final : public app::CellObserver {
 public:
  void on_state(app::State, app::State, hal::Nanos) override {}
  void on_phase(app::Phase, std::uint32_t, int, hal::Nanos) override {}
  void on_alarm(const app::Alarm&, const char*) override {}
  void on_carcass_start(std::uint32_t, hal::Nanos) override {}
  void on_plan(std::uint32_t, const app::PlanSummary&, bool, const char*) override {}
  void on_cut_done(std::uint32_t, int, hal::Nanos) override {}
  void on_carcass_end(const app::CarcassResult&, hal::Nanos) override {}
};

std::unique_ptr<hal::CanBus> open_link(const config::RobotLinkConfig& l, const hal::Clock& clock, const char* which) {
  if (l.transport == config::LinkTransport::Can) {
    hal::SocketCanOptions o;
    o.interface = l.can_interface;
    auto bus = std::make_unique<hal::SocketCanBus>(o, clock);
    if (auto r = bus->open(); !r) {
      throw EnvironmentError(std::string("ovicut run: ") + which + ": cannot open CAN interface " + l.can_interface +
                             ": " + r.error().what + ": " + std::strerror(r.error().err));
    }
    return bus;
  }
  auto bus = std::make_unique<hal::UdpCanBus>(clock);
  if (auto r = bus->open(l.udp_local, l.udp_remote); !r) {
    throw EnvironmentError(std::string("ovicut run: ") + which + ": cannot open UDP link " + l.udp_local + " -> " +
                           l.udp_remote + ": " + r.error().what);
  }
  return bus;
}

}  // namespace

int run_run(const config::CellConfig& cfg, const RunOptions& o) {
  // Before anything is reserved: no page fault in the control cycle.
  if (auto m = app::lock_process_memory(); !m)
    std::fprintf(stderr, "ovicut run: warning: memory not locked: %s\n", m.error().c_str());
  hal::SystemClock clock;
  // Calibration: refused for production if missing, expired or out of limits.
  Pose X, Y;
  bool calib_ok = false;
  hal::Nanos calib_expires = INT64_MAX;
  if (auto c = app::read_calib_json(cfg.calibration.file)) {
    X = c->X;
    Y = c->Y;
    // When it passes its age limit, on the control cycle's clock: the cell
    // checks it before every carcass (issue 11).
    if (const auto when = app::parse_iso8601_utc(c->date)) {
      const auto left =
          *when + std::chrono::hours(24) * cfg.calibration.max_age_days - std::chrono::system_clock::now();
      calib_expires = clock.now() + std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    }
    // The same check the cell's calibration mode applies: date, age, residuals.
    if (auto v = app::check_validity(*c, cfg.calibration, std::chrono::system_clock::now()); v) {
      calib_ok = true;
    } else {
      std::fprintf(stderr, "ovicut run: %s: %s (production refused: CALIBRATION_INVALID)\n",
                   cfg.calibration.file.c_str(), v.error().c_str());
    }
  } else {
    std::fprintf(stderr, "ovicut run: %s (production refused: CALIBRATION_INVALID)\n", c.error().c_str());
  }
  auto master = std::make_unique<hal::LibmodbusMaster>(drivers::libmodbus_options(cfg.valve_terminal), clock);
  drivers::ValveTerminal vt(*master, cfg.valve_terminal, cfg.carcass_id, clock);
  auto scan_bus = open_link(cfg.scan_link, clock, "scan_link");
  auto cut_bus = open_link(cfg.cut_link, clock, "cut_link");
  // The scanner link to the bridge on the scanner PC (docs/scanner-link.md), or none.
  std::unique_ptr<hal::Scanner> scanner = std::make_unique<UnavailableScanner>();
  if (cfg.scanner.transport == config::ScannerTransport::Tcp)
    scanner = std::make_unique<hal::TcpScanner>(drivers::tcp_scanner_options(cfg.scanner));
  // Each carcass's plan (JSON, SVG, RAPID) is kept in the output folder.
  std::filesystem::create_directories(cfg.paths.output_dir);
  app::PlanWorker planner(cfg, Y, cfg.paths.output_dir);
  std::filesystem::create_directories(std::filesystem::path(cfg.paths.journal).parent_path().empty()
                                          ? "."
                                          : std::filesystem::path(cfg.paths.journal).parent_path());
  auto recovered = app::read_journal(cfg.paths.journal);
  if (!recovered) throw EnvironmentError("ovicut run: " + recovered.error().what);
  app::Journal journal(cfg.paths.journal);
  journal.set_names(app::cell_journal_names());
  std::string err;
  if (!journal.open(&err)) throw EnvironmentError("ovicut run: journal: " + err);
  NullObserver none;
  app::JournalObserver obs(journal, &none);
  app::CellOptions co;
  co.calibrate = o.calibrate;  // saved to [calibration] file, taken into use when valid
  app::Cell cell(cfg, vt, *scan_bus, *cut_bus, *scanner, planner, obs, co);
  cell.set_calibration(X, Y, calib_ok);
  cell.set_calibration_expiry(calib_expires);
  if (recovered->carcass_in_cell)
    cell.recover_unknown_carcass(recovered->carcass_id);
  else if (recovered->last_carcass_id > 0)
    cell.set_next_carcass_id(recovered->last_carcass_id + 1);

  app::StatusPublisher status;
  app::StatusFileWriter status_writer(status, cfg.paths.status);
  app::ControlServer control(cfg.paths.control_socket, &status);
  if (!status_writer.start(&err)) throw EnvironmentError("ovicut run: status file: " + err);
  if (!control.start(&err)) throw EnvironmentError("ovicut run: control socket: " + err);
  if (!vt.start_thread()) throw EnvironmentError("ovicut run: cannot start the valve terminal's I/O thread");
  app::WatchdogFeeder watchdog(app::watchdog_period() / 2);
  if (app::watchdog_period().count() > 0) watchdog.start();

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  (void)app::notify_ready();

  const hal::Nanos period = hal::ms_to_ns(cfg.timing.control_period_ms);
  const hal::Nanos t0 = clock.now();
  hal::Nanos next = t0;
  app::StatusSnapshot snap;
  std::uint64_t n = 0, overruns = 0;
  while (!g_stop.load()) {
    const hal::Nanos now = clock.now();
    app::ControlRequest req;
    while (control.poll(req)) {
      const char* why = "";
      const bool ok = cell.command(app::to_cell_command(static_cast<int>(req.command)), &why);
      control.reply(req.id, ok, why);
    }
    cell.step(now);
    watchdog.kick();
    if (++n % 50 == 0) {  // the status file a few times a second
      app::fill_status(cell, "production", hal::ns_to_s(now - t0), snap);
      snap.cycle_overruns = overruns;
      status.publish(snap);
    }
    next += period;
    const hal::Nanos after = clock.now();
    if (after > next) {
      ++overruns;
      next = after;
    }
    timespec ts{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
  // Stop both robots and the cutter; leave the clamps as they are.
  (void)app::notify_stopping();
  (void)cell.command(app::Command::Stop);
  for (int i = 0; i < 50; ++i) {
    cell.stop_robots_and_cutter();
    cell.step(clock.now());
    timespec ts{0, 4'000'000};
    nanosleep(&ts, nullptr);
  }
  control.stop();
  status_writer.stop();
  watchdog.stop();
  vt.stop_thread();
  journal.close();
  std::fprintf(stderr, "ovicut run: stopped (%llu control periods, %llu overruns)\n",
               static_cast<unsigned long long>(n), static_cast<unsigned long long>(overruns));
  return kExitOk;
}

}  // namespace ovicut::cli
