#include "app/simulation/sim_cell.hpp"

#include "app/simulation/report_observer.hpp"
#include "app/simulation/sim_calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "app/calibration/calib_json.hpp"
#include "app/cell/cell_journal.hpp"
#include "app/journal/journal.hpp"
#include "app/journal/journal_reader.hpp"
#include "app/mqtt/mqtt_session.hpp"
#include "app/status/status_publisher.hpp"
#include "app/cell/cell_status.hpp"
#include "app/planning/plan_worker.hpp"
#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "sim/can/virtual_can_bus.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/cell/sim_scanner.hpp"
#include "sim/robot/robot_simulator.hpp"
#include "sim/valve_terminal/faults.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"
#include "sim/valve_terminal/virtual_modbus_master.hpp"

namespace ovicut::simulation {

struct SimCell::Impl {
  const config::CellConfig cfg;
  SimRunOptions opt;
  hal::ManualClock clock;
  std::unique_ptr<sim::ValveTerminalServer> server;
  std::unique_ptr<sim::ValveTerminalModel> local_model;  // in-process terminal
  std::unique_ptr<hal::ModbusMaster> master;
  std::unique_ptr<drivers::ValveTerminal> vt;
  sim::VirtualCanBus can{sim::VirtualCanOptions{4, 4096, 1024, 0, 1}};
  std::unique_ptr<sim::RobotSimulator> scan_robot, cut_robot;
  std::unique_ptr<sim::SimScanner> scanner;
  std::unique_ptr<app::PlanWorker> planner;
  std::unique_ptr<mqtt::MqttSession> mqtt;  // [mqtt] (docs/mqtt.md): outlives the journal that feeds it
  app::StatusPublisher status;              // read by the MQTT publisher
  std::string calib_date;
  std::unique_ptr<app::Journal> journal;
  ReportObserver report;
  std::unique_ptr<app::JournalObserver> jobs;
  std::unique_ptr<app::Cell> cell;
  std::unique_ptr<sim::PlantMonitor> monitor;
  std::optional<sim::CarcassModel> carcass;
  std::uint32_t presented = 0;
  hal::Nanos absent_since = -1;
  bool hook_empty = false;  // the last carcass has left
  std::vector<bool> injected;
  hal::Nanos t0 = 0;
  hal::Nanos period = 0;
  bool calib_valid = true;
  std::uint32_t recover_next_id = 0;
  Pose X, Y;

  Impl(const config::CellConfig& c, const SimRunOptions& o) : cfg(c), opt(o), report(o.progress, o.carcasses) {}

  template <typename F>
  auto with_model(F&& f) {
    if (server) return server->with_model(std::forward<F>(f));
    return f(*local_model);
  }

  // The master's timeout against the in-process server (see build()).
  [[nodiscard]] int lockstep_response_timeout_ms() const {
    return std::max(cfg.valve_terminal.response_timeout_ms, 1000);
  }

  void build() {
    period = hal::ms_to_ns(cfg.timing.control_period_ms);
    if (!opt.out_dir.empty()) std::filesystem::create_directories(opt.out_dir);
    // Valve terminal.
    if (opt.valve_terminal == SimValveTerminal::Tcp) {
      sim::VtServerOptions so;
      so.external_time = true;
      // Lockstep: the model runs on simulated time, so the master's wall-clock
      // timeout only has to tell a dead server from a busy machine (a loaded
      // test runner starves the server thread for tens of ms). The injected
      // slow_responses fault stays longer than that timeout.
      so.slow_response = hal::ms_to_ns(4 * lockstep_response_timeout_ms());
      server = std::make_unique<sim::ValveTerminalServer>(cfg.valve_terminal.map, so);
      auto port = server->start();
      if (!port) throw std::runtime_error("cannot start the valve-terminal simulator on 127.0.0.1");
      clock.set(server->now());  // the model's clock starts at the server's
    } else if (opt.valve_terminal == SimValveTerminal::InProcess) {
      local_model = std::make_unique<sim::ValveTerminalModel>(cfg.valve_terminal.map, 0);
    }
    t0 = clock.now();
    report.t0 = t0;
    if (opt.valve_terminal == SimValveTerminal::InProcess) {
      master = std::make_unique<sim::VirtualModbusMaster>(*local_model);
    } else {
      hal::LibmodbusOptions lo;
      lo.host = opt.valve_terminal == SimValveTerminal::External ? opt.external_host : "127.0.0.1";
      lo.port = opt.valve_terminal == SimValveTerminal::External ? opt.external_port : server->port();
      lo.unit_id = cfg.valve_terminal.unit_id;
      lo.response_timeout = hal::ms_to_ns(cfg.valve_terminal.response_timeout_ms);
      lo.reconnect_min = hal::ms_to_ns(cfg.valve_terminal.reconnect_min_ms);
      lo.reconnect_max = hal::ms_to_ns(cfg.valve_terminal.reconnect_max_ms);
      master = std::make_unique<hal::LibmodbusMaster>(lo, clock);
    }
    config::ValveTerminalConfig vt_cfg = cfg.valve_terminal;
    if (opt.valve_terminal == SimValveTerminal::Tcp) vt_cfg.response_timeout_ms = lockstep_response_timeout_ms();
    vt = std::make_unique<drivers::ValveTerminal>(*master, vt_cfg, cfg.carcass_id, clock);
    if (auto r = vt->configure(); !r) throw std::runtime_error(std::string(r.error().message()));
    // Robots on the virtual bus: endpoints 0/1 the controller's links, 2/3 the robots.
    auto scfg = sim::RobotSimConfig::scanning(cfg);
    auto ccfg = sim::RobotSimConfig::cutting(cfg);
    scan_robot = std::make_unique<sim::RobotSimulator>(scfg, can.endpoint(2));
    cut_robot = std::make_unique<sim::RobotSimulator>(ccfg, can.endpoint(3));
    scanner = std::make_unique<sim::SimScanner>(cfg, clock, *scan_robot, *cut_robot);
    // Calibration: given, or the cell's own calibration mode, or the generator's.
    if (opt.calibration) {
      X = opt.calibration->X;
      Y = opt.calibration->Y;
    } else if (!opt.calibrate) {
      SimCalibration c = calibrate_simulated_cell(cfg, opt.out_dir);
      X = c.X;
      Y = c.Y;
      calib_valid = c.valid;
      calib_date = c.date;
    }
    std::optional<app::JournalRecovery> recovered;
    if (!opt.journal.empty()) {
      // Like the real controller: a journal left by a crash tells which
      // carcass was in the cell.
      if (opt.recover_from_journal) {
        auto rec = app::read_journal(opt.journal);
        if (!rec) throw std::runtime_error("journal: " + rec.error().what);
        recovered = *rec;
        if (opt.progress && rec->skipped > 0) {
          std::fprintf(stderr, "journal: %zu damaged record(s) skipped\n", rec->skipped);
        }
      }
      journal = std::make_unique<app::Journal>(opt.journal);
      journal->set_names(app::cell_journal_names());
      std::string err;
      if (calib_date.empty() && !opt.out_dir.empty()) {
        if (auto f = app::read_calib_json(opt.out_dir + "/calib.json")) calib_date = f->date;
      }
      mqtt = mqtt::MqttSession::create(cfg, opt.journal, calib_date);  // null: [mqtt] is off
      if (mqtt) journal->set_tap(&mqtt->tap());
      if (!journal->open(&err)) throw std::runtime_error("journal: " + err);
      if (mqtt && !mqtt->start(&status, &err)) throw std::runtime_error(err);
      jobs = std::make_unique<app::JournalObserver>(*journal, &report);
    }
    planner = std::make_unique<app::PlanWorker>(cfg, Y, opt.out_dir);
    app::CellOptions co;
    co.carcass_limit = opt.carcasses;
    co.ignore_carcass_release = opt.valve_terminal == SimValveTerminal::External;
    co.calibrate = opt.calibrate && !opt.calibrate_on_command;  // calibration mode
    co.mutation = opt.mutation;
    co.calibration_file = !opt.calibration_file.empty() ? opt.calibration_file
                          : opt.out_dir.empty()         ? std::string()
                                                        : opt.out_dir + "/calib.json";
    app::CellObserver& obs = jobs ? static_cast<app::CellObserver&>(*jobs) : report;
    cell = std::make_unique<app::Cell>(cfg, *vt, can.endpoint(0), can.endpoint(1), *scanner, *planner, obs, co);
    if (auto r = cell->configure(); !r) throw std::runtime_error(std::string(r.error().message()));
    bool expired = false;
    for (const auto& f : opt.faults) expired = expired || f.name == "calibration_expired";
    cell->set_calibration(X, Y, calib_valid && !expired);
    if (recovered && recovered->carcass_in_cell) {
      if (opt.progress) {
        std::fprintf(stderr, "journal: carcass %u was in the cell (phase %s) at the last stop: its state is unknown\n",
                     recovered->carcass_id, app::to_string(static_cast<app::Phase>(recovered->last_phase)));
      }
      cell->recover_unknown_carcass(recovered->carcass_id);
    } else if (recovered && recovered->last_carcass_id > 0 &&
               cfg.carcass_id.source == config::CarcassIdSource::Counter) {
      recover_next_id = recovered->last_carcass_id + 1;
      cell->set_next_carcass_id(recover_next_id);
    }
    sim::PlantMonitorOptions mo;
    mo.calibration = opt.calibrate;  // the simulator's own mode: C1 instead of I2/I3
    mo.min_clamp_kpa = cfg.valve_terminal.min_clamp_pressure_kpa;
    mo.min_supply_kpa = cfg.valve_terminal.min_supply_pressure_kpa;
    mo.scans_per_carcass = static_cast<int>(cfg.scan.poses.size());
    mo.bounds = sim::ReactionBounds::from_config(cfg);
    monitor = std::make_unique<sim::PlantMonitor>(mo);
    injected.assign(opt.faults.size(), false);
    if (opt.calibrate && opt.carcasses == 0 && (local_model || server)) {
      with_model([&](sim::ValveTerminalModel& m) {  // calibration mode: an empty hook
        m.set_carcass_present(false);
        return 0;
      });
    } else {
      present_next();
    }
  }

  // The status for the MQTT publisher, as `ovicut run` publishes it (no allocation).
  void publish_status(hal::Nanos now) {
    app::StatusSnapshot snap;
    app::fill_status(*cell, opt.calibrate ? "calibration" : "production", hal::ns_to_s(now - t0), snap);
    status.publish(snap);
  }

  void present_next() {
    ++presented;
    const std::uint64_t seed = (opt.seed != 0 ? opt.seed : cfg.sim.seed) * 1000003u + presented;
    carcass.emplace(sim::CarcassModel::random(seed));
    scanner->set_carcass(&*carcass);
    if (local_model || server)
      with_model([&](sim::ValveTerminalModel& m) {
        m.set_carcass_present(true);
        return 0;
      });
  }

  void apply_fault(const std::string& name) {
    if (auto f = sim::fault_from_name(name)) {
      if (local_model || server) {
        with_model([&](sim::ValveTerminalModel& m) {
          m.inject(*f, clock.now(), 0);
          return 0;
        });
      }
      return;
    }
    if (name.rfind("scan_robot.", 0) == 0) {
      (void)scan_robot->inject_fault(name.substr(11));
    } else if (name.rfind("cut_robot.", 0) == 0) {
      (void)cut_robot->inject_fault(name.substr(10));
    } else if (name == "calibration_expires") {
      cell->set_calibration_expiry(clock.now());  // passes its age limit now, while running
    } else if (name == "scan_failed") {
      scanner->set_fail_next(true);
    } else if (name == "plan_rejected") {
      // A lamb far below the size envelope (cutting-scheme.md: 0.8 to 1.5 m
      // tall), seen whole by the scans: the planner must refuse it.
      sim::CarcassParams p = carcass->params();
      p.height_mm *= 0.5;
      carcass.emplace(p);
      scanner->set_carcass(&*carcass);
    }
  }

  void step_devices(hal::Nanos now) {
    if (local_model || server)
      with_model([&](sim::ValveTerminalModel& m) {
        m.step(now);
        return 0;
      });
    can.step(now);
    scan_robot->step(now);
    cut_robot->step(now);
    can.step(now);
    scanner->wait();  // lockstep with the render thread
    // with the calibration solver
    if (cell) cell->calibration_run().wait_solver();
    // and with the planner: simulated time does not run on while it works
    // (bounded at 60 s of wall time: a loaded machine may take seconds)
    for (int i = 0; i < 300000 && planner && planner->poll() == app::PlanStatus::Busy; ++i) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  void present_carcasses(hal::Nanos now) {
    if (opt.valve_terminal == SimValveTerminal::External) return;
    // The carcass moves on once its clamps are open; the next hangs 2 s later.
    // The last one leaves too, and then the hook stays empty.
    const bool ended = report.results.size() >= presented;
    if (ended && !hook_empty) {
      if (absent_since < 0) {
        absent_since = now;
        with_model([&](sim::ValveTerminalModel& m) {
          m.set_carcass_present(false);
          return 0;
        });
        scanner->set_carcass(nullptr);
      } else if (presented >= opt.carcasses) {
        hook_empty = true;
      } else if (now - absent_since > hal::ms_to_ns(2000)) {
        absent_since = -1;
        present_next();
      }
    }
  }
};

SimCell::SimCell(const config::CellConfig& cfg, const SimRunOptions& opt) : p_(std::make_unique<Impl>(cfg, opt)) {
  p_->build();
}

SimCell::~SimCell() {
  // A run that ended mid-plan (stop_on_violation): the planner reads the
  // Cell's scans, so it finishes before the Cell goes.
  for (int i = 0; i < 300000 && p_ && p_->planner && p_->planner->poll() == app::PlanStatus::Busy; ++i)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  if (p_ && p_->journal) p_->journal->close();
  if (p_ && p_->mqtt) p_->mqtt->stop();  // the outbox's last records, while the broker is there
  if (p_ && p_->server) p_->server->stop();
}

app::Cell& SimCell::cell() { return *p_->cell; }
app::Journal* SimCell::journal() { return p_->journal.get(); }
mqtt::MqttSession* SimCell::mqtt() { return p_->mqtt.get(); }
hal::Nanos SimCell::now() const { return p_->clock.now(); }
app::Phase SimCell::phase() const { return p_->cell->phase(); }
const sim::RobotSimulator& SimCell::scan_robot() const { return *p_->scan_robot; }
const sim::RobotSimulator& SimCell::cut_robot() const { return *p_->cut_robot; }
void SimCell::inject(const std::string& fault) { p_->apply_fault(fault); }

SimRunResult SimCell::run() {
  Impl& s = *p_;
  SimRunResult res;
  const auto wall0 = std::chrono::steady_clock::now();
  const hal::Nanos limit = static_cast<hal::Nanos>(s.opt.max_sim_s_per_carcass * 1e9) *
                           static_cast<hal::Nanos>(std::max<std::uint32_t>(1, s.opt.carcasses));
  bool started = false, stop_sent = false;
  hal::Nanos rest_since = -1;
  constexpr hal::Nanos kSettle = hal::ms_to_ns(1000);
  std::uint32_t fault_carcass_seen = 0;
  if (measure_steps) res.step_compute_us.reserve(static_cast<std::size_t>(limit / s.period) + 1);
  for (std::uint64_t n = 0;; ++n) {
    s.clock.advance(s.period);
    const hal::Nanos now = s.clock.now();
    s.step_devices(now);
    (void)s.vt->exchange_once(now);
    // Faults: at the first entry into their phase on their carcass.
    for (std::size_t i = 0; i < s.opt.faults.size(); ++i) {
      const auto& f = s.opt.faults[i];
      if (s.injected[i]) continue;
      const bool on_carcass = s.cell->carcass_id() >= f.carcass || f.phase == app::Phase::None;
      if (on_carcass && (f.phase == app::Phase::None || s.cell->phase() == f.phase)) {
        s.apply_fault(f.name);
        s.injected[i] = true;
        fault_carcass_seen = s.cell->carcass_id();
      }
    }
    const auto t_step = std::chrono::steady_clock::now();
    if (s.opt.before_cycle != nullptr) s.opt.before_cycle();
    s.cell->step(now);
    if (s.opt.after_cycle != nullptr) s.opt.after_cycle();
    if (measure_steps) {
      res.step_compute_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_step).count());
    }
    // The plant monitor sees only the plant (the mode from the options, not the cell).
    if (s.server || s.local_model) {
      s.with_model([&](sim::ValveTerminalModel& m) {
        s.monitor->step(now, sim::PlantView{&m, s.scan_robot.get(), s.cut_robot.get(), s.scanner.get()});
        return 0;
      });
    } else {
      s.monitor->step(now, sim::PlantView{nullptr, s.scan_robot.get(), s.cut_robot.get(), s.scanner.get()});
    }
    if (s.opt.stop_on_violation && s.monitor->violations() > 0) {
      s.cell->abandon_carcass(now);
      break;
    }
    if (s.opt.on_step) s.opt.on_step(*this);
    if (s.mqtt && n % 10 == 0) s.publish_status(now);
    s.present_carcasses(now);
    // The operator: reset and start once; nobody answers a Hold.
    const app::State st = s.cell->state();
    if (s.opt.external_operator) {
      if (s.opt.stop != nullptr && s.opt.stop->load()) break;
    } else if (!started) {
      if (st == app::State::Aborted) (void)s.cell->command(app::Command::Clear);  // the operator clears (I8)
      if (st == app::State::Stopped) (void)s.cell->command(app::Command::Reset);
      if (st == app::State::Idle) {
        (void)s.cell->command(app::Command::Start);
        started = s.cell->state() != app::State::Idle;
      }
    } else if (!stop_sent && s.report.results.size() >= s.opt.carcasses && !s.cell->sterilising() &&
               (st == app::State::Suspended ||
                (st == app::State::Execute && s.cell->phase() == app::Phase::WaitCarcass))) {
      // Every carcass has left the cell and the blade is sterilised: the operator stops the line.
      (void)s.cell->command(app::Command::Stop);
      stop_sent = true;
    } else if (st == app::State::Held || st == app::State::Aborted || st == app::State::Stopped ||
               st == app::State::Complete) {
      // A resting state ends the run once it has lasted kSettle: a Hold on a
      // refused motion may be followed by the alarm that caused it (a
      // debounced E-stop aborts a Held cell).
      if (rest_since < 0) rest_since = now;
      if (st == app::State::Aborted || st == app::State::Complete || now - rest_since >= kSettle) {
        if (st != app::State::Complete) s.cell->abandon_carcass(now);
        res.ended_held = st == app::State::Held;
        break;
      }
    } else {
      rest_since = -1;
    }
    if (now - s.t0 > limit && !s.opt.external_operator) {
      s.cell->abandon_carcass(now);
      break;
    }
    if (s.opt.realtime) {
      const auto due = wall0 + std::chrono::nanoseconds(now - s.t0);
      std::this_thread::sleep_until(due);
    }
    res.steps = n + 1;
  }
  (void)fault_carcass_seen;
  res.carcasses = s.report.results;
  res.interlock_violations = s.monitor->violations();
  res.violations = s.monitor->messages();
  for (std::size_t i = 0; i < sim::kPlantRuleCount; ++i)
    res.violations_by_rule[i] = s.monitor->violations(static_cast<sim::PlantRule>(i));
  res.reactions = s.monitor->reactions();
  res.coverage = s.monitor->coverage();
  res.cut_retracts = s.cut_robot->retracts();
  res.sim_seconds = hal::ns_to_s(s.clock.now() - s.t0);
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.end_state = app::to_string(s.cell->state());
  bool all = res.carcasses.size() == s.opt.carcasses;
  for (const auto& c : res.carcasses) all = all && c.completed;
  res.ok = all && res.interlock_violations == 0;
  if (s.mqtt) s.publish_status(s.clock.now());
  if (s.journal) {
    s.journal->request_sync();
    (void)s.journal->wait_synced(std::chrono::milliseconds(2000));
  }
  return res;
}

}  // namespace ovicut::simulation
