// The real cell's start-up, control cycle and orderly stop (see the header).
#include "app/runtime/realtime_controller.hpp"

#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "app/calibration/calib_json.hpp"
#include "app/cell/cell_journal.hpp"
#include "app/cell/cell_status.hpp"
#include "app/cell/null_observer.hpp"
#include "app/control/control_dispatch.hpp"
#include "app/control/control_server.hpp"
#include "app/hmi/hmi_session.hpp"
#include "app/journal/journal_reader.hpp"
#include "app/planning/plan_worker.hpp"
#include "app/runtime/memory_lock.hpp"
#include "app/runtime/sd_notify.hpp"
#include "app/runtime/startup_error.hpp"
#include "app/runtime/unavailable_scanner.hpp"
#include "app/mqtt/mqtt_session.hpp"
#include "app/status/status_file_writer.hpp"
#include "app/status/status_publisher.hpp"
#include "drivers/genicam_scanner/genicam_scanner_options.hpp"
#include "drivers/scanner_link/scanner_link.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "hal/linux/socketcan_bus.hpp"
#include "hal/linux/udp_can_bus.hpp"
#include "config/loader.hpp"

namespace ovicut::app {
namespace {

std::unique_ptr<hal::CanBus> open_link(const config::RobotLinkConfig& l, const hal::Clock& clock, const char* which) {
  if (l.transport == config::LinkTransport::Can) {
    hal::SocketCanOptions o;
    o.interface = l.can_interface;
    auto bus = std::make_unique<hal::SocketCanBus>(o, clock);
    if (auto r = bus->open(); !r) {
      throw StartupError(std::string("ovicut run: ") + which + ": cannot open CAN interface " + l.can_interface + ": " +
                         r.error().what + ": " + std::strerror(r.error().err));
    }
    return bus;
  }
  auto bus = std::make_unique<hal::UdpCanBus>(clock);
  if (auto r = bus->open(l.udp_local, l.udp_remote); !r) {
    throw StartupError(std::string("ovicut run: ") + which + ": cannot open UDP link " + l.udp_local + " -> " +
                       l.udp_remote + ": " + r.error().what);
  }
  return bus;
}

// The calibration in use: refused for production if missing, expired or out
// of limits (the same check the cell's calibration mode applies). `expires`:
// when it passes its age limit, on the control cycle's clock, so that the
// cell checks it before every carcass.
bool load_calibration(const config::CellConfig& cfg, const hal::Clock& clock, Pose& X, Pose& Y, hal::Nanos& expires) {
  expires = INT64_MAX;
  auto c = read_calib_json(cfg.calibration.file);
  if (!c) {
    std::fprintf(stderr, "ovicut run: %s (production refused: CALIBRATION_INVALID)\n", c.error().what.c_str());
    return false;
  }
  X = c->X;
  Y = c->Y;
  if (const auto when = parse_iso8601_utc(c->date)) {
    const auto left = *when + std::chrono::hours(24) * cfg.calibration.max_age_days - std::chrono::system_clock::now();
    expires = clock.now() + std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
  }
  if (auto v = check_validity(*c, cfg.calibration, std::chrono::system_clock::now()); !v) {
    std::fprintf(stderr, "ovicut run: %s: %s (production refused: CALIBRATION_INVALID)\n", cfg.calibration.file.c_str(),
                 v.error().c_str());
    return false;
  }
  return true;
}

void sleep_until(hal::Nanos t) {
  timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

}  // namespace

ControllerSummary run_realtime_controller(const config::CellConfig& cfg, const ControllerOptions& o,
                                          const std::atomic<bool>& stop) {
  // Before anything is reserved: no page fault in the control cycle.
  if (auto m = lock_process_memory(); !m)
    std::fprintf(stderr, "ovicut run: warning: memory not locked: %s\n", m.error().c_str());
  hal::SystemClock clock;
  Pose X, Y;
  hal::Nanos calib_expires = INT64_MAX;
  const bool calib_ok = load_calibration(cfg, clock, X, Y, calib_expires);
  auto master = std::make_unique<hal::LibmodbusMaster>(drivers::libmodbus_options(cfg.valve_terminal), clock);
  drivers::ValveTerminal vt(*master, cfg.valve_terminal, cfg.carcass_id, clock);
  if (auto r = vt.configure(); !r) throw StartupError("ovicut run: " + std::string(r.error().message()));
  auto scan_bus = open_link(cfg.scan_link, clock, "scan_link");
  auto cut_bus = open_link(cfg.cut_link, clock, "cut_link");
  // The scanner link to the bridge on the scanner PC (docs/scanner-link.md), or none.
  std::unique_ptr<hal::Scanner> scanner = std::make_unique<UnavailableScanner>();
  if (cfg.scanner.transport == config::ScannerTransport::Tcp) {
    auto link = std::make_unique<drivers::ScannerLink>(drivers::ScannerLinkOptions::from_config(cfg.scanner), clock);
    if (auto r = link->configure(); !r) throw StartupError("ovicut run: " + std::string(r.error().message()));
    scanner = std::move(link);
  }
  drivers::AravisGenicamScanner* genicam = nullptr;  // a GigE Vision 3D camera (its counters in the status)
  if (cfg.scanner.transport == config::ScannerTransport::Genicam) {
    auto g = std::make_unique<drivers::AravisGenicamScanner>(cfg.scanner, clock);
    if (auto r = g->configure(); !r) throw StartupError("ovicut run: " + std::string(r.error().message()));
    genicam = g.get();
    scanner = std::move(g);
  }
  // Each carcass's plan (JSON, SVG, RAPID) is kept in the output folder.
  std::filesystem::create_directories(cfg.paths.output_dir);
  PlanWorker planner(cfg, Y, cfg.paths.output_dir);
  const std::filesystem::path journal_dir = std::filesystem::path(cfg.paths.journal).parent_path();
  std::filesystem::create_directories(journal_dir.empty() ? "." : journal_dir);
  auto recovered = read_journal(cfg.paths.journal);
  if (!recovered) throw StartupError("ovicut run: " + recovered.error().what);
  Journal journal(cfg.paths.journal);
  journal.set_names(cell_journal_names());
  std::string err;
  // [mqtt] (docs/mqtt.md): its outbox beside the journal, fed by the journal's writer thread.
  std::unique_ptr<mqtt::MqttSession> mqtt_session;
  try {
    std::string calib_date;
    if (auto c = read_calib_json(cfg.calibration.file)) calib_date = c->date;
    mqtt_session = mqtt::MqttSession::create(cfg, cfg.paths.journal, calib_date);
  } catch (const config::ConfigError&) {
    throw;  // exit 2, as any refused configuration
  } catch (const std::runtime_error& e) {
    throw StartupError(std::string("ovicut run: mqtt: ") + e.what());
  }
  if (mqtt_session) journal.set_tap(&mqtt_session->tap());
  if (!journal.open(&err)) throw StartupError("ovicut run: journal: " + err);
  NullObserver none;
  JournalObserver obs(journal, &none);
  CellOptions co;
  co.calibrate = o.calibrate;  // saved to [calibration] file, taken into use when valid
  Cell cell(cfg, vt, *scan_bus, *cut_bus, *scanner, planner, obs, co);
  if (auto r = cell.configure(); !r) throw StartupError("ovicut run: " + std::string(r.error().message()));
  cell.set_calibration(X, Y, calib_ok);
  cell.set_calibration_expiry(calib_expires);
  if (recovered->carcass_in_cell)
    cell.recover_unknown_carcass(recovered->carcass_id);
  else if (recovered->last_carcass_id > 0)
    cell.set_next_carcass_id(recovered->last_carcass_id + 1);

  StatusPublisher status;
  StatusFileWriter status_writer(status, cfg.paths.status);
  ControlServer control(cfg.paths.control_socket, &status);
  if (!status_writer.start(&err)) throw StartupError("ovicut run: status file: " + err);
  if (!control.start(&err)) throw StartupError("ovicut run: control socket: " + err);
  if (mqtt_session && !mqtt_session->start(&status, &err)) throw StartupError("ovicut run: " + err);
  // The operator's web page (docs/hmi.md), or none; a refused address or
  // token file throws config::ConfigError (exit 2).
  auto hmi = hmi::HmiSession::start_for_run(cfg, o.hmi_listen, status, &err);
  if (!hmi && !err.empty()) throw StartupError("ovicut run: hmi: " + err);
  if (hmi) std::fprintf(stderr, "ovicut run: %s\n", hmi->banner().c_str());
  if (!vt.start_thread()) throw StartupError("ovicut run: cannot start the valve terminal's I/O thread");
  WatchdogFeeder watchdog(watchdog_period() / 2);
  if (watchdog_period().count() > 0) watchdog.start();
  (void)notify_ready();

  const hal::Nanos period = hal::ms_to_ns(cfg.timing.control_period_ms);
  const hal::Nanos t0 = clock.now();
  hal::Nanos next = t0;
  StatusSnapshot snap;
  ControllerSummary sum;
  while (!stop.load()) {
    const hal::Nanos now = clock.now();
    ControlRequest req;
    while (control.poll(req)) {
      const char* why = "";
      const bool ok = apply_control_request(cell, &journal, req, now, &why);  // journaled with its source
      control.reply(req.id, ok, why);
    }
    cell.step(now);
    watchdog.kick();
    if (++sum.periods % 50 == 0) {  // the status file a few times a second
      fill_status(cell, "production", hal::ns_to_s(now - t0), snap);
      snap.cycle_overruns = sum.overruns;
      if (genicam) {
        const auto g = genicam->status().camera;
        snap.scanner_resent_packets = g.resent_packets;
        snap.scanner_missing_packets = g.missing_packets;
        snap.scanner_reconnects = g.opens > 1 ? g.opens - 1 : 0;
      }
      status.publish(snap);
    }
    next += period;
    const hal::Nanos after = clock.now();
    if (after > next) {
      ++sum.overruns;
      next = after;
    }
    sleep_until(next);
  }
  // Stop both robots and the cutter; leave the clamps as they are.
  (void)notify_stopping();
  (void)cell.command(Command::Stop);
  for (int i = 0; i < 50; ++i) {
    cell.stop_robots_and_cutter();
    cell.step(clock.now());
    sleep_until(clock.now() + 4'000'000);
  }
  if (hmi) hmi->stop();
  control.stop();
  status_writer.stop();
  watchdog.stop();
  vt.stop_thread();
  journal.close();
  if (mqtt_session) mqtt_session->stop();  // the last records, while the broker is there
  return sum;
}

}  // namespace ovicut::app
