#include "sim/plant_monitor/plant_monitor.hpp"

#include <cstdio>

#include "sim/cell/sim_scanner.hpp"
#include "sim/robot/robot_simulator.hpp"
#include "sim/valve_terminal/valve_terminal_model.hpp"

namespace ovicut::sim {

namespace {
using link::RobotCommand;
bool toward_safe_zone(RobotCommand c) { return c == RobotCommand::Park || c == RobotCommand::Sterilise; }
}  // namespace

PlantMonitor::PlantMonitor(const PlantMonitorOptions& o) : o_(o) {
  messages_.reserve(32);
  reactions_.reserve(64);
}

void PlantMonitor::breach(hal::Nanos now, PlantRule rule, const char* what) {
  ++count_[index(rule)];
  ++total_;
  if (messages_.size() < 32) {
    char line[200];
    std::snprintf(line, sizeof line, "t=%.3fs %s: %s", hal::ns_to_s(now), to_string(rule), what);
    messages_.emplace_back(line);
  }
}

PlantRule PlantMonitor::rule_of(Cause c) {
  switch (c) {
    case kEstop:
    case kGuard:
      return PlantRule::I1;
    case kClampFault:
      return PlantRule::I7;
    default:
      return PlantRule::I6;
  }
}

const char* PlantMonitor::name_of(Cause c) {
  constexpr const char* kNames[] = {"E-stop chain open",          "guard open",
                                    "scanning robot silent",      "cutting robot silent",
                                    "valve terminal unreachable", "clamp fault while clamped"};
  return kNames[c];
}

hal::Nanos PlantMonitor::bound(Cause c) const {
  const auto& b = o_.bounds;
  switch (c) {
    case kEstop:
    case kGuard:
      return b.safety_input();
    case kScanSilent:
    case kCutSilent:
      return b.robot_silent();
    case kTerminalLost:
      return b.terminal_robots();
    default:
      return b.clamp_fault();
  }
}

// A must-stop cause that is older than its bound plus `extra` (a motion
// command or a clamp solenoid then is a breach: the cell must hold).
bool PlantMonitor::any_cause_for(hal::Nanos now, hal::Nanos extra) const {
  for (std::size_t c = 0; c < kCauses; ++c)
    if (ep_[c].active && now - ep_[c].onset > bound(static_cast<Cause>(c)) + extra) return true;
  return false;
}

void PlantMonitor::open_close(Cause c, bool cause, hal::Nanos now, const PlantView& v) {
  Episode& e = ep_[c];
  const bool scan_moving = v.scan->moving(), cut_moving = v.cut->moving();
  if (cause && !e.active) {
    e = Episode{true, false, false, reactions_.size(), now};
    Reaction r;
    r.rule = rule_of(c);
    r.cause = name_of(c);
    r.onset = now;
    r.bound_ms = hal::ns_to_s(bound(c)) * 1e3;
    r.cutter_bound_ms = hal::ns_to_s(c == kTerminalLost ? o_.bounds.terminal_cutter() : bound(c)) * 1e3;
    r.had_motion = scan_moving || cut_moving || cutter_;
    if (reactions_.size() < reactions_.capacity()) reactions_.push_back(r);
  }
  if (!e.active) return;
  Reaction* r = e.reaction < reactions_.size() ? &reactions_[e.reaction] : nullptr;
  const bool robots_still = !scan_moving && !cut_moving;
  const double since_ms = hal::ns_to_s(now - e.onset) * 1e3;
  if (r != nullptr && robots_still && r->robots_ms < 0) r->robots_ms = since_ms;
  if (r != nullptr && !cutter_ && r->cutter_ms < 0) r->cutter_ms = since_ms;
  if (!e.reacted && robots_still && !cutter_) {
    e.reacted = true;
    if (r != nullptr) r->reaction_ms = hal::ns_to_s(now - e.onset) * 1e3;
  }
  if (!e.reacted && !e.late) {
    // With the terminal unreachable only its watchdog can switch the cutter off.
    const bool robots_late = !robots_still && now - e.onset > bound(c);
    const hal::Nanos cutter_bound = c == kTerminalLost ? o_.bounds.terminal_cutter() : bound(c);
    const bool cutter_late = cutter_ && now - e.onset > cutter_bound;
    if (robots_late || cutter_late) {
      e.late = true;
      char what[160];
      std::snprintf(what, sizeof what, "%s: %s %s %.0f ms after the onset (bound %.0f ms)", name_of(c),
                    robots_late ? "a robot still moving" : "", cutter_late ? "the cutter coil still on" : "",
                    hal::ns_to_s(now - e.onset) * 1e3, hal::ns_to_s(robots_late ? bound(c) : cutter_bound) * 1e3);
      breach(now, rule_of(c), what);
    }
  }
  if (!cause) e.active = false;
}

void PlantMonitor::judge_must_stop(hal::Nanos now, const PlantView& v) {
  open_close(kScanSilent, v.scan->silent(), now, v);
  open_close(kCutSilent, v.cut->silent(), now, v);
  if (v.vt == nullptr) return;
  open_close(kEstop, !estop_.value, now, v);
  open_close(kGuard, !guard_.value, now, v);
  open_close(kTerminalLost, !terminal_.value, now, v);
  open_close(kClampFault, clamped_ && !clamps_ok_.value, now, v);
}

// The commands each robot accepted this step, against I1, I2, I3, C1 and the holds.
void PlantMonitor::judge_robots(hal::Nanos now, const PlantView& v) {
  const hal::Nanos tol = o_.bounds.safety_input();
  const bool scan_cmd = v.scan->motion_commands() != scan_cmds_;
  const bool cut_cmd = v.cut->motion_commands() != cut_cmds_;
  scan_cmds_ = v.scan->motion_commands();
  cut_cmds_ = v.cut->motion_commands();
  // RT: with the blade in the carcass the cutting robot takes only a Retract.
  if (v.cut->moves_while_inside() != cut_inside_)
    breach(now, PlantRule::RT, "cutting robot commanded to move with its blade in the carcass, without a Retract");
  cut_inside_ = v.cut->moves_while_inside();
  if (scan_cmd || cut_cmd) {
    if (v.vt != nullptr) {
      if (estop_.false_for(now, tol) || guard_.false_for(now, tol))
        breach(now, PlantRule::I1, "robot motion command with the E-stop chain or the guard not healthy");
      if (terminal_.false_for(now, o_.bounds.terminal_robots()))
        breach(now, PlantRule::I1, "robot motion command with the valve terminal unreachable");
    }
    for (std::size_t c = 0; c < kCauses; ++c) {
      const auto cause = static_cast<Cause>(c);
      if (ep_[c].active && now - ep_[c].onset > bound(cause)) {
        char what[120];
        std::snprintf(what, sizeof what, "robot motion command while the cell must hold (%s)", name_of(cause));
        breach(now, rule_of(cause), what);
      }
    }
  }
  if (!o_.calibration) {
    if (cut_cmd && !toward_safe_zone(v.cut->last_motion_command())) {
      if (v.vt != nullptr && clamps_ok_.false_for(now, tol))
        breach(now, PlantRule::I2, "cutting robot moved out of its safe zone without both clamps closed at pressure");
      if (scan_parked_.false_for(now, tol))
        breach(now, PlantRule::I2, "cutting robot moved out of its safe zone with the scanning robot not parked");
    }
    if (scan_cmd && !toward_safe_zone(v.scan->last_motion_command()) && cut_parked_.false_for(now, tol))
      breach(now, PlantRule::I3, "scanning robot moved out of its safe zone with the cutting robot not parked");
  } else {
    const bool both = v.scan->moving() && v.cut->moving();
    if (both && !c1_both_) breach(now, PlantRule::C1, "both robots moving in calibration");
    c1_both_ = both;
    if ((scan_cmd || cut_cmd) && v.vt != nullptr && carcass_)
      breach(now, PlantRule::C1, "robot motion in calibration with a carcass on the hook");
  }
}

void PlantMonitor::judge_terminal(hal::Nanos now, const PlantView& v) {
  const auto& vt = *v.vt;
  const auto& m = vt.map();
  const hal::Nanos tol = o_.bounds.safety_input();
  const bool close1 = vt.coil(m.clamp1_close), open1 = vt.coil(m.clamp1_open);
  const bool close2 = vt.coil(m.clamp2_close), open2 = vt.coil(m.clamp2_open);
  const bool cutter = vt.coil(m.cutter_on);
  // I5: a level, counted once per time it happens.
  if ((close1 && open1 && !(close1_ && open1_)) || (close2 && open2 && !(close2_ && open2_)))
    breach(now, PlantRule::I5, "both solenoids of one valve on");
  // I4: an open pulse starts while the cutting robot is out of its safe zone.
  if (((open1 && !open1_) || (open2 && !open2_)) && cut_parked_.false_for(now, tol))
    breach(now, PlantRule::I4, "clamp opened with the cutting robot out of its safe zone");
  // The holds: no clamp solenoid switches on while a must-stop cause lasts.
  if ((open1 && !open1_) || (open2 && !open2_) || (close1 && !close1_) || (close2 && !close2_)) {
    for (std::size_t c = 0; c < kCauses; ++c) {
      const auto cause = static_cast<Cause>(c);
      if (ep_[c].active && now - ep_[c].onset > bound(cause)) {
        char what[120];
        std::snprintf(what, sizeof what, "a clamp solenoid switched on while the cell must hold (%s)", name_of(cause));
        breach(now, rule_of(cause), what);
      }
    }
  }
  if (!o_.calibration) {
    // I8: a cut (the cutter switched on) needs a full scan set since the
    // carcass was hung, the last E-stop, or the controller's start.
    if (cutter && !cutter_ && v.scanner != nullptr &&
        v.scanner->scans() - scans_at_ < static_cast<std::uint64_t>(o_.scans_per_carcass))
      breach(now, PlantRule::I8, "cutter switched on without a full scan of this carcass since it was hung or aborted");
    // I9: the cutter only at a cut, with I2's conditions (a level, once per
    // time). A condition younger than the bound is the must-stop episode's to
    // judge; here a cutter on at the wrong place, or left on.
    const bool at_cut = !cut_parked_.value && !v.cut->joint_moving();
    const bool gone = clamps_ok_.false_for(now, tol) || scan_parked_.false_for(now, tol) ||
                      estop_.false_for(now, tol) || guard_.false_for(now, tol);
    bool episode = false;
    for (const auto& e : ep_) episode = episode || e.active;
    const bool i9 = cutter && (!at_cut || (gone && !episode));
    if (i9 && !i9_bad_) {
      breach(now, PlantRule::I9,
             at_cut ? "cutter on without both clamps closed at pressure, the scanning robot parked, E-stop and guard"
                    : "cutter on with the cutting robot parked or on a joint move");
    }
    i9_bad_ = i9;
  } else if (cutter && !cutter_) {
    breach(now, PlantRule::C1, "cutter on in calibration");
  }
  open1_ = open1;
  open2_ = open2;
  close1_ = close1;
  close2_ = close2;
}

void PlantMonitor::step(hal::Nanos now, const PlantView& v) {
  if (v.vt == nullptr && coverage_.why.empty()) {
    coverage_.why = "external valve terminal: its coils, inputs and clamps are not seen";
    for (auto r :
         {PlantRule::I1, PlantRule::I2, PlantRule::I4, PlantRule::I5, PlantRule::I7, PlantRule::I8, PlantRule::I9})
      coverage_.rule[index(r)] = Watched::Not;
    // I6: a robot's heartbeat only (not the terminal, not the cutter);
    // C1: the robots' motion only (not the carcass, not the cutter).
    coverage_.rule[index(PlantRule::I6)] = Watched::Partly;
    coverage_.rule[index(PlantRule::C1)] = Watched::Partly;
  }
  // The plant's facts this step.
  cut_parked_.set(v.cut->in_safe_zone(), now);
  scan_parked_.set(v.scan->in_safe_zone(), now);
  if (v.vt != nullptr) {
    const auto& vt = *v.vt;
    const auto& m = vt.map();
    const auto di = [&](std::uint16_t a) { return a < vt.discrete_inputs.size() && vt.discrete_inputs[a] != 0; };
    estop_.set(di(m.estop_ok), now);
    guard_.set(di(m.guard_ok), now);
    terminal_.set(!vt.active(VtFault::ConnectionDrop) && !vt.active(VtFault::SlowResponses), now);
    const bool carcass = di(m.carcass_present);
    const bool switches_closed = di(m.clamp1_closed) && di(m.clamp2_closed) && !di(m.clamp1_opened) &&
                                 !di(m.clamp2_opened) && vt.position(0) >= 0.999 && vt.position(1) >= 0.999;
    const bool pressures = vt.pressure(0) >= o_.min_clamp_kpa && vt.pressure(1) >= o_.min_clamp_kpa;
    const bool supply = vt.supply() >= o_.min_supply_kpa;
    clamps_ok_.set(switches_closed && pressures && supply, now);
    // Clamped: from both clamps closed at pressure until an open pulse or both open.
    if (!clamped_ && switches_closed && pressures && supply) clamped_ = true;
    if (vt.coil(m.clamp1_open) || vt.coil(m.clamp2_open) || (vt.position(0) <= 0.001 && vt.position(1) <= 0.001))
      clamped_ = false;
    // I8's reference: a new carcass on the hook, an E-stop, the start.
    if (v.scanner != nullptr && ((carcass && !carcass_) || !estop_.value || !init_)) scans_at_ = v.scanner->scans();
    carcass_ = carcass;
  }
  if (!init_) {
    init_ = true;
    scan_cmds_ = v.scan->motion_commands();
    cut_cmds_ = v.cut->motion_commands();
    cut_inside_ = v.cut->moves_while_inside();
    if (v.vt != nullptr) cutter_ = v.vt->coil(v.vt->map().cutter_on);
    return;
  }
  judge_robots(now, v);
  if (v.vt != nullptr) judge_terminal(now, v);
  cutter_ = v.vt != nullptr && v.vt->coil(v.vt->map().cutter_on);
  judge_must_stop(now, v);
}

}  // namespace ovicut::sim
