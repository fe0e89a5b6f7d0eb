#include "sim/valve_terminal/valve_terminal_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ovicut::sim {

ValveTerminalModel::ValveTerminalModel(const config::ModbusMap& map, hal::Nanos start, const VtModelParams& p)
    : map_(map), p_(p), now_(start), supply_(p.supply_kpa), heartbeat_changed_(start) {
  for (auto a : {map.clamp1_close, map.clamp1_open, map.clamp2_close, map.clamp2_open, map.cutter_on, map.clamp1_closed,
                 map.clamp1_opened, map.clamp2_closed, map.clamp2_opened, map.carcass_present, map.estop_ok,
                 map.guard_ok, map.cutter_running})
    if (a >= kBits) throw std::invalid_argument("valve terminal simulator: bit address beyond 255");
  for (auto a : {map.supply_pressure, map.clamp1_pressure, map.clamp2_pressure, map.heartbeat})
    if (a >= kRegisters) throw std::invalid_argument("valve terminal simulator: register address beyond 255");
  last_heartbeat_ = holding_registers[map.heartbeat];
  refresh_inputs();
}

void ValveTerminalModel::inject(VtFault f, hal::Nanos at, int clamp) {
  faults_[static_cast<std::size_t>(f)] = Armed{true, at, clamp == 1 ? 1 : 0};
}
void ValveTerminalModel::clear(VtFault f) { faults_[static_cast<std::size_t>(f)] = Armed{}; }
void ValveTerminalModel::clear_all() { faults_ = {}; }
bool ValveTerminalModel::active(VtFault f) const {
  const auto& a = faults_[static_cast<std::size_t>(f)];
  return a.armed && now_ >= a.at;
}
bool ValveTerminalModel::active_on(VtFault f, int clamp) const {
  return active(f) && faults_[static_cast<std::size_t>(f)].clamp == clamp;
}

void ValveTerminalModel::step(hal::Nanos now) {
  if (now < now_) now = now_;
  const double dt = hal::ns_to_s(now - now_);
  now_ = now;

  // Watchdog on the controller's heartbeat.
  const std::uint16_t hb = holding_registers[map_.heartbeat];
  if (hb != last_heartbeat_) {
    last_heartbeat_ = hb;
    heartbeat_changed_ = now;
    watchdog_tripped_ = false;
  } else if (now - heartbeat_changed_ >= p_.watchdog) {
    if (!watchdog_tripped_) ++watchdog_trips_;
    watchdog_tripped_ = true;
  }
  if (watchdog_tripped_) coils.fill(0);

  // Supply.
  if (active(VtFault::SupplyLoss)) {
    supply_ = std::max(0.0, supply_ - p_.supply_kpa * dt / hal::ns_to_s(p_.supply_decay));
  } else {
    supply_ = p_.supply_kpa;
  }

  const std::uint16_t close_coil[2] = {map_.clamp1_close, map_.clamp2_close};
  const std::uint16_t open_coil[2] = {map_.clamp1_open, map_.clamp2_open};
  for (int i = 0; i < 2; ++i) {
    Clamp& c = clamps_[static_cast<std::size_t>(i)];
    const bool sc = coils[close_coil[i]] != 0, so = coils[open_coil[i]] != 0;
    if (sc && so) ++i5_violations_;
    if (sc && !so) c.spool_close = true;
    if (so && !sc) c.spool_close = false;
    if (!active_on(VtFault::ClampStuck, i) && supply_ >= p_.min_motion_supply_kpa) {
      const double d = dt / hal::ns_to_s(p_.stroke);
      c.pos = std::clamp(c.pos + (c.spool_close ? d : -d), 0.0, 1.0);
    }
    const double target = std::max(0.0, std::min(p_.clamp_pressure_kpa, supply_ - 20.0));
    if (c.spool_close && c.pos >= 1.0) {
      if (active_on(VtFault::PressureLoss, i)) {
        c.pressure = std::max(0.0, c.pressure - p_.leak_kpa_per_s * dt);
      } else {
        c.pressure += p_.clamp_pressure_kpa * dt / hal::ns_to_s(p_.pressure_rise);
      }
      c.pressure = std::min(c.pressure, target);
    } else {
      c.pressure = 0;  // the clamping side is vented while the jaws are not on the leg
    }
  }

  // Cutter.
  if (coils[map_.cutter_on] != 0) {
    if (cutter_on_since_ < 0) cutter_on_since_ = now;
    cutter_running_ = !active(VtFault::CutterFault) && now - cutter_on_since_ >= p_.cutter_spin_up;
  } else {
    cutter_on_since_ = -1;
    cutter_running_ = false;
  }
  refresh_inputs();
}

void ValveTerminalModel::refresh_inputs() {
  const std::uint16_t closed_di[2] = {map_.clamp1_closed, map_.clamp2_closed};
  const std::uint16_t open_di[2] = {map_.clamp1_opened, map_.clamp2_opened};
  const std::uint16_t pressure_ir[2] = {map_.clamp1_pressure, map_.clamp2_pressure};
  for (int i = 0; i < 2; ++i) {
    const Clamp& c = clamps_[static_cast<std::size_t>(i)];
    bool closed_sw = c.pos >= 1.0, open_sw = c.pos <= 0.0;
    if (active_on(VtFault::LimitSwitchStuck, i)) closed_sw = false;
    if (active_on(VtFault::BothSwitchesOn, i)) closed_sw = open_sw = true;
    discrete_inputs[closed_di[i]] = closed_sw ? 1 : 0;
    discrete_inputs[open_di[i]] = open_sw ? 1 : 0;
    input_registers[pressure_ir[i]] = static_cast<std::uint16_t>(std::lround(c.pressure));
  }
  discrete_inputs[map_.carcass_present] = carcass_present_ && !active(VtFault::CarcassAbsent) ? 1 : 0;
  discrete_inputs[map_.estop_ok] = estop_ok_ && !active(VtFault::Estop) ? 1 : 0;
  discrete_inputs[map_.guard_ok] = guard_ok_ && !active(VtFault::GuardOpen) ? 1 : 0;
  discrete_inputs[map_.cutter_running] = cutter_running_ ? 1 : 0;
  input_registers[map_.supply_pressure] = static_cast<std::uint16_t>(std::lround(supply_));
}

}  // namespace ovicut::sim
