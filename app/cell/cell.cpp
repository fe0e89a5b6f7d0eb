// The Cell's state machine, alarms and outputs; the carcass cycle's phases are
// in cell_cycle.cpp, the gate in cell_gate.cpp.
#include "app/cell/cell.hpp"

#include "app/safety/clamp_fault_alarm.hpp"
#include "config/capacities.hpp"

namespace ovicut::app {

Cell::Cell(const config::CellConfig& cfg, drivers::ValveTerminal& vt, hal::CanBus& scan_bus, hal::CanBus& cut_bus,
           hal::Scanner& scanner, PlanService& planner, CellObserver& observer, const CellOptions& opt)
    : cfg_(cfg),
      opt_(opt),
      vt_(vt),
      scanner_(scanner),
      planner_(planner),
      obs_(observer),
      clamps_(cfg.valve_terminal, cfg.safety.debounce_ms),
      safety_(cfg.safety),
      scan_link_(cfg.scan_link, scan_bus, *this, config::kScanLinkPathPoints),
      cut_link_(cfg.cut_link, cut_bus, *this, config::robot_path_points(cfg.capacity)),
      next_id_(static_cast<std::uint32_t>(cfg.carcass_id.first)),
      // Calibration mode (cell_calibration.cpp).
      calib_run_(cfg, opt.calibration_file.empty() ? cfg.calibration.file : opt.calibration_file, opt.motion_timeout),
      calib_requested_(opt.calibrate) {
  const std::size_t n = cfg.scan.poses.size();
  scans_.resize(n);
  for (auto& s : scans_) s.reserve(static_cast<std::size_t>(cfg.capacity.max_points_per_scan));
  flange_.resize(n);
}

Expected<void, drivers::DriverError> Cell::configure() {
  if (auto r = clamps_.configure(); !r) return r;
  if (auto r = scan_link_.configure(); !r) return r;
  return cut_link_.configure();
}

void Cell::set_calibration(const Pose& X, const Pose& Y, bool valid) {
  X_ = X;
  Y_ = Y;
  calib_valid_ = valid;
}

const char* Cell::calibration_status() const {
  if (!calib_valid_) return "missing, expired or out of limits: production refused; run the calibration mode";
  if (now_ >= calib_expires_) return "expired while running: no new carcass is started; run the calibration mode";
  return "valid";
}

void Cell::recover_unknown_carcass(std::uint32_t carcass_id) {
  carcass_id_ = carcass_id;
  // The carcass still on the hook keeps its id when it is scanned again.
  if (cfg_.carcass_id.source == config::CarcassIdSource::Counter) next_id_ = carcass_id;
  fresh_scan_ = false;
  state_ = State::Aborted;
  alarms_.raise(AlarmCode::CarcassStateUnknown, now_, carcass_id);
  obs_.on_alarm(Alarm{AlarmCode::CarcassStateUnknown, now_, carcass_id, 0}, "I8", "");
}

bool Cell::command(Command c, const char** why) {
  const auto next = after_command(state_, c);
  if (!next) {
    if (why != nullptr) *why = "not allowed in this state";
    return false;
  }
  if ((c == Command::Start || c == Command::Unhold || c == Command::Unsuspend) &&
      (!in_.estop_ok || !in_.guard_ok || !in_.terminal_ok)) {
    if (why != nullptr) *why = "E-stop chain, guard or valve terminal not healthy";
    return false;
  }
  // A rollback swaps X and Y when its file check ends: a carcass started
  // before that would be scanned with one calibration and cut with the other.
  if (c == Command::Start && rollback_pending_) {
    if (why != nullptr) *why = "a calibration rollback is being checked";
    return false;
  }
  enter(*next, now_);
  if (why != nullptr) *why = "accepted";
  return true;
}

void Cell::step(hal::Nanos now) {
  now_ = now;
  read_inputs(now);
  InterlockMutator::blind(*this);
  judge_alarms(now);
  step_state(now);
  step_rollback(now);   // a requested calibration rollback's outcome (off-thread file work)
  poll_sterilise(now);  // the dwell may end in any state (Suspended between carcasses)
  InterlockMutator::act(*this, now);
  write_outputs(now);
}

void Cell::read_inputs(hal::Nanos now) {
  vt_in_ = vt_.inputs();
  safety_.step(now, vt_in_);
  scan_link_.step(now);
  cut_link_.step(now);

  const auto& ss = scan_link_.status();
  const auto& cs = cut_link_.status();
  InterlockInputs i;
  i.mode = calib_mode_ ? Mode::Calibration : Mode::Production;  // C1 instead of I2/I3
  i.terminal_ok = !safety_.terminal_lost();
  i.estop_ok = !safety_.terminal_lost() && safety_.estop() == drivers::SignalState::Healthy && vt_in_.estop_ok;
  i.guard_ok = !safety_.terminal_lost() && safety_.guard() == drivers::SignalState::Healthy && vt_in_.guard_ok;
  i.carcass_present = safety_.carcass_present();  // debounced
  i.clamps_closed = clamps_.all_closed();
  i.clamps_open = clamps_.all_open();
  i.clamp_pressure_ok = clamps_.pressure_ok();
  i.supply_ok = vt_in_.valid && clamps_.supply_ok();
  i.clamp_switches_ok = true;
  for (int k = 0; k < drivers::ClampBank::kClamps; ++k) {
    if (clamps_.fault(k) == drivers::ClampFault::SensorDisagree) i.clamp_switches_ok = false;
    if (vt_in_.valid && clamps_.switch_closed(k) && clamps_.switch_open(k)) i.clamp_switches_ok = false;
  }
  i.clamped = in_carcass_ && (phase_ >= Phase::ScanMove && phase_ <= Phase::Sterilise);
  i.scan_link_ok = !scan_link_.heartbeat_lost() && ss.valid;
  i.cut_link_ok = !cut_link_.heartbeat_lost() && cs.valid;
  i.scan_parked = ss.valid && ss.in_safe_zone && !ss.moving;
  i.cut_parked = cs.valid && cs.in_safe_zone && !cs.moving;
  i.scan_moving = !ss.valid || ss.moving;
  i.cut_moving = !cs.valid || cs.moving;
  i.fresh_scan = fresh_scan_;
  i.in_cut_window = in_cut_window_;
  i.cutter_fault = alarms_.active(AlarmCode::CutterFault);
  in_ = i;
}

void Cell::raise(AlarmCode c, hal::Nanos now, std::int32_t detail, const char* rule, const char* reason) {
  if (InterlockMutator::drops(*this, rule)) return;
  if (!alarms_.raise(c, now, carcass_id_, detail)) return;
  obs_.on_alarm(alarms_[alarms_.size() - 1], rule, reason);
  if (in_carcass_ && result_.alarm_count < static_cast<int>(result_.alarms.size())) {
    bool seen = false;
    for (int k = 0; k < result_.alarm_count; ++k) seen = seen || result_.alarms[static_cast<std::size_t>(k)] == c;
    if (!seen) result_.alarms[static_cast<std::size_t>(result_.alarm_count++)] = c;
  }
  apply_reaction(alarm_info(c).reaction);
}

void Cell::stop_motion() {
  cutter_cmd_ = false;
  in_cut_window_ = false;
  sterilising_ = false;  // a stopped dwell has not sterilised the blade
  (void)scan_link_.stop();
  (void)cut_link_.stop();
}

void Cell::apply_reaction(Reaction r) {
  if (r == Reaction::Warn) return;
  stop_motion();
  Command c = r == Reaction::Abort ? Command::Abort : (r == Reaction::Stop ? Command::Stop : Command::Hold);
  if (calib_mode_ && c == Command::Hold) c = Command::Stop;  // a calibration is never resumed: it stops
  if (auto next = after_command(state_, c)) {
    enter(*next, now_);
  } else if (c == Command::Hold && (state_ == State::Starting || state_ == State::Resetting)) {
    if (auto s = after_command(state_, Command::Stop)) enter(*s, now_);
  }
}

// The conditions that stop the cell whatever it is doing (I1, I6, I7, C1's
// carcass rule), and the drivers' own faults.
void Cell::judge_alarms(hal::Nanos now) {
  if (safety_.terminal_lost()) {
    // I6: unknown is not an E-stop; hold only while there is something to hold.
    if (state_ != State::Stopped && state_ != State::Aborted) raise(AlarmCode::ValveTerminalLost, now, 0, "I6");
    return;
  }
  if (safety_.estop_tripped()) raise(AlarmCode::Estop, now, 0, "I1");
  if (safety_.guard_open() && state_ != State::Stopped && state_ != State::Aborted)
    raise(AlarmCode::GuardOpen, now, 0, "I1");
  const bool active = state_ != State::Stopped && state_ != State::Aborted && state_ != State::Idle;
  if (!active) return;
  if (scan_link_.heartbeat_lost()) raise(AlarmCode::RobotHeartbeatLost, now, 1, "I6");
  if (cut_link_.heartbeat_lost()) raise(AlarmCode::RobotHeartbeatLost, now, 2, "I6");
  if (scan_link_.status().valid && scan_link_.status().fault) raise(AlarmCode::RobotFault, now, 1);
  if (cut_link_.status().valid && cut_link_.status().fault) raise(AlarmCode::RobotFault, now, 2);
  for (int k = 0; k < drivers::ClampBank::kClamps; ++k)
    if (const auto fa = alarm_for(clamps_.fault(k))) raise(fa->code, now, k + 1, fa->rule);
  if (in_.clamped && !in_.supply_ok) raise(AlarmCode::SupplyLow, now, 0, "I7");
  if (in_.clamped && !in_.clamp_switches_ok) raise(AlarmCode::ClampSensorDisagree, now, 0, "I7");
  if (in_carcass_ && in_.clamped && !in_.carcass_present) raise(AlarmCode::CarcassLost, now);
  // The cutter's running signal must follow its command.
  const bool running = safety_.cutter_running();
  if (cutter_cmd_ && phase_ == Phase::CutRun && !running) raise(AlarmCode::CutterFault, now, 1);
  if (!cutter_cmd_ && running && now - phase_start_ > hal::ms_to_ns(cfg_.cutter.spin_up_ms) * 4 &&
      phase_ != Phase::CutSpinDown) {
    raise(AlarmCode::CutterFault, now, 2);
  }
}

void Cell::enter(State s, hal::Nanos now) {
  if (s == state_) return;
  const State from = state_;
  state_ = s;
  state_start_ = now;
  command_sent_ = false;
  if (s != State::Execute && calib_mode_) end_calibration_mode();
  obs_.on_state(from, s, now);
  switch (s) {
    case State::Holding:
    case State::Stopping:
    case State::Aborting:
      stop_motion();
      break;
    case State::Aborted:
      fresh_scan_ = false;  // I8
      break;
    case State::Execute:
      if (from == State::Unholding) {
        set_phase(Phase::Recover, now);
      } else if (from == State::Starting || from == State::Unsuspending) {
        if (!in_carcass_ && !calib_mode_) set_phase(Phase::WaitCarcass, now);
      }
      break;
    default:
      break;
  }
}

bool Cell::robots_parked() const { return in_.scan_parked && in_.cut_parked; }
bool Cell::robots_still() const {
  const auto& a = scan_link_.status();
  const auto& b = cut_link_.status();
  return (!a.valid || !a.moving) && (!b.valid || !b.moving);
}

void Cell::step_state(hal::Nanos now) {
  switch (state_) {
    case State::Execute:
      if (calib_mode_) {
        step_calibration(now);
      } else {
        step_cycle(now);
      }
      break;
    case State::Holding:
    case State::Stopping:
    case State::Aborting:
      stop_motion();
      if (robots_still() || now - state_start_ > hal::ms_to_ns(2000)) {
        if (state_ == State::Aborting) {
          if (in_carcass_) end_carcass(false, now);
        }
        if (state_ == State::Stopping && in_carcass_) end_carcass(false, now);
        enter(*after_complete(state_), now);
      }
      break;
    case State::Clearing:
    case State::Resetting: {
      // Faults are reset and alarms cleared only when their causes are gone.
      if (!command_sent_) {
        clamps_.reset_faults();
        (void)scan_link_.reset_fault();
        (void)cut_link_.reset_fault();
        alarms_.clear_all();
        command_sent_ = true;
      }
      if (state_ == State::Clearing) {
        enter(State::Stopped, now);
        break;
      }
      // Resetting: park both robots, one after the other (never both moving).
      if (!in_.scan_parked && !in_.scan_moving && !in_.cut_moving) (void)scan_link_.park();
      if (in_.scan_parked && !in_.cut_parked && !in_.cut_moving && retract_step()) (void)cut_link_.park();
      if (robots_parked() && in_.terminal_ok) enter(State::Idle, now);
      break;
    }
    case State::Starting:
      if (calib_requested_) {
        start_calibration(now);
        break;
      }
      if (!calibration_ok()) {
        raise(AlarmCode::CalibrationInvalid, now);
        break;
      }
      enter(State::Execute, now);
      break;
    case State::Unholding:
      alarms_.clear_all();
      clamps_.reset_faults();
      (void)scan_link_.reset_fault();
      (void)cut_link_.reset_fault();
      enter(State::Execute, now);
      break;
    case State::Suspending:
      if (robots_parked()) enter(State::Suspended, now);
      break;
    case State::Suspended:
      if (in_.carcass_present) enter(State::Unsuspending, now);
      break;
    case State::Unsuspending:
      enter(State::Execute, now);
      break;
    case State::Completing:
      if (robots_parked()) enter(State::Complete, now);
      break;
    default:
      break;
  }
}

void Cell::abandon_carcass(hal::Nanos now) {
  if (in_carcass_) end_carcass(false, now);
}

void Cell::write_outputs(hal::Nanos now) {
  drivers::VtOutputs out{};
  clamps_.step(now, vt_in_, out);
  out.cutter_on = cutter_cmd_;
  const bool skip_i5 = InterlockMutator::outputs(*this, out);
  // Every coil that would be on passes the table; stopping is always allowed.
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (out.clamp_close[ku] && out.clamp_open[ku] && !skip_i5) {
      out.clamp_close[ku] = out.clamp_open[ku] = false;
      ++refused_;
      raise(AlarmCode::InterlockRefused, now, k + 1, "I5");
    }
    if (out.clamp_open[ku]) {
      if (const InterlockRule* r =
              InterlockMutator::gate(*this, Request{RequestKind::ClampOpen, Robot::Cutting, false})) {
        out.clamp_open[ku] = false;
        ++refused_;
        raise(AlarmCode::InterlockRefused, now, k + 1, r->id);
      }
    }
    if (out.clamp_close[ku]) {
      if (const InterlockRule* r =
              InterlockMutator::gate(*this, Request{RequestKind::ClampClose, Robot::Cutting, false})) {
        out.clamp_close[ku] = false;
        ++refused_;
        raise(AlarmCode::InterlockRefused, now, k + 1, r->id);
      }
    }
  }
  if (out.cutter_on) {
    if (!runs_cycle(state_)) {
      out.cutter_on = false;
    } else if (const InterlockRule* r =
                   InterlockMutator::gate(*this, Request{RequestKind::CutterOn, Robot::Cutting, false})) {
      out.cutter_on = false;
      cutter_cmd_ = false;
      ++refused_;
      raise(AlarmCode::InterlockRefused, now, 0, r->id);
    }
  }
  vt_.set_outputs(out);
}

}  // namespace ovicut::app
