#include "drivers/clamp_bank/clamp_bank.hpp"

#include <cassert>

namespace ovicut::drivers {

const char* to_string(ClampState s) {
  switch (s) {
    case ClampState::Unknown:
      return "unknown";
    case ClampState::Open:
      return "open";
    case ClampState::Closing:
      return "closing";
    case ClampState::Closed:
      return "closed";
    case ClampState::Opening:
      return "opening";
    case ClampState::Fault:
      return "fault";
  }
  return "?";
}

const char* to_string(ClampFault f) {
  switch (f) {
    case ClampFault::None:
      return "none";
    case ClampFault::StrokeTimeout:
      return "stroke timeout";
    case ClampFault::SensorDisagree:
      return "sensor disagree";
    case ClampFault::PressureLow:
      return "pressure low";
    case ClampFault::SupplyLow:
      return "supply low";
    case ClampFault::TerminalLost:
      return "terminal lost";
  }
  return "?";
}

ClampBank::ClampBank(const config::ValveTerminalConfig& cfg, int debounce_ms)
    : pulse_(hal::ms_to_ns(cfg.pulse_ms)),
      stroke_timeout_(hal::ms_to_ns(cfg.stroke_timeout_ms)),
      settle_(hal::ms_to_ns(cfg.settle_ms)),
      min_clamp_kpa_(cfg.min_clamp_pressure_kpa),
      min_supply_kpa_(cfg.min_supply_pressure_kpa),
      sw_closed_{InputDebouncer(hal::ms_to_ns(debounce_ms)), InputDebouncer(hal::ms_to_ns(debounce_ms))},
      sw_open_{InputDebouncer(hal::ms_to_ns(debounce_ms)), InputDebouncer(hal::ms_to_ns(debounce_ms))} {}

Expected<void, DriverError> ClampBank::configure() const {
  const hal::Nanos debounce = sw_closed_[0].debounce();
  if (stroke_timeout_ <= pulse_ + debounce)
    return unexpected(DriverError::make(
        DriverErrorCode::BadSetting,
        "valve_terminal.stroke_timeout_ms: %lld ms is not longer than pulse_ms + safety.debounce_ms (%lld ms)",
        static_cast<long long>(stroke_timeout_ / 1'000'000), static_cast<long long>((pulse_ + debounce) / 1'000'000)));
  if (min_clamp_kpa_ < 0 || min_supply_kpa_ < 0)
    return unexpected(
        DriverError::make(DriverErrorCode::BadSetting,
                          "valve_terminal: min_clamp_pressure_kpa and min_supply_pressure_kpa must be >= 0"));
  return {};
}

void ClampBank::command_close() { pending_ = Command::Close; }
void ClampBank::command_open() { pending_ = Command::Open; }

void ClampBank::reset_faults() {
  for (auto& c : c_)
    if (c.state == ClampState::Fault) c = Clamp{};  // last_pulse None: the next command pulses
  pending_ = Command::None;
}

bool ClampBank::any_fault() const { return c_[0].state == ClampState::Fault || c_[1].state == ClampState::Fault; }
ClampFault ClampBank::first_fault() const { return c_[0].fault != ClampFault::None ? c_[0].fault : c_[1].fault; }
bool ClampBank::all_closed() const { return c_[0].state == ClampState::Closed && c_[1].state == ClampState::Closed; }
bool ClampBank::all_open() const { return c_[0].state == ClampState::Open && c_[1].state == ClampState::Open; }
bool ClampBank::pressure_ok() const { return all_closed() && c_[0].pressure_ok && c_[1].pressure_ok; }

void ClampBank::set_fault(Clamp& c, ClampFault f, hal::Nanos now) {
  c.state = ClampState::Fault;
  c.fault = f;
  c.fault_at = now;
  c.pulse_close = c.pulse_open = false;
  c.pressure_ok = false;
}

void ClampBank::step(hal::Nanos now, const VtInputs& raw, VtOutputs& out) {
  const Command cmd = pending_;
  pending_ = Command::None;
  supply_ok_ = raw.valid && static_cast<int>(raw.supply_kpa) >= min_supply_kpa_;
  VtInputs in = raw;  // the rules below see the debounced switches only
  for (std::size_t k = 0; k < kClamps; ++k) {
    sw_closed_[k].step(now, raw.valid, raw.clamp_closed[k]);
    sw_open_[k].step(now, raw.valid, raw.clamp_open[k]);
    in.clamp_closed[k] = sw_closed_[k].value();
    in.clamp_open[k] = sw_open_[k].value();
  }
  for (int i = 0; i < kClamps; ++i) {
    Clamp& c = c_[idx(i)];
    step_clamp(c, i, now, in, cmd);
    const auto k = idx(i);
    if (c.pulse_close && c.pulse_open) {  // I5: cannot happen by construction; never let it out
      assert(false && "I5: both solenoids of one valve");
      ++i5_violations_;
      c.pulse_close = c.pulse_open = false;
    }
    out.clamp_close[k] = c.pulse_close;
    out.clamp_open[k] = c.pulse_open;
  }
}

void ClampBank::step_clamp(Clamp& c, int i, hal::Nanos now, const VtInputs& in, Command cmd) {
  if (c.state == ClampState::Fault) {
    c.pulse_close = c.pulse_open = false;
    return;
  }
  if (!in.valid) {
    if (c.state == ClampState::Unknown && cmd == Command::None) return;  // never read yet: nothing to lose
    set_fault(c, ClampFault::TerminalLost, now);
    return;
  }
  const auto k = idx(i);
  const bool closed_sw = in.clamp_closed[k], open_sw = in.clamp_open[k];
  const bool pressure = static_cast<int>(in.clamp_kpa[k]) >= min_clamp_kpa_;
  if (closed_sw && open_sw) return set_fault(c, ClampFault::SensorDisagree, now);

  // A command the clamp already satisfies pulses anyway unless this bank's last pulse
  // went that way: after start-up or a fault the spool may sit the other way.
  const bool close_done =
      (c.state == ClampState::Closed || c.state == ClampState::Closing) && c.last_pulse == Command::Close;
  const bool open_done =
      (c.state == ClampState::Open || c.state == ClampState::Opening) && c.last_pulse == Command::Open;
  if (cmd == Command::Close && !close_done) {
    if (!supply_ok_) return set_fault(c, ClampFault::SupplyLow, now);
    c.state = ClampState::Closing;
    c.move_start = now;
    c.switch_at = -1;
    c.pulse_open = false;  // a reversal ends the other pulse in the same step
    c.pulse_close = true;
    c.last_pulse = Command::Close;
  } else if (cmd == Command::Open && !open_done) {
    if (!supply_ok_) return set_fault(c, ClampFault::SupplyLow, now);
    c.state = ClampState::Opening;
    c.move_start = now;
    c.pulse_close = false;
    c.pulse_open = true;
    c.last_pulse = Command::Open;
  }
  if ((c.pulse_close || c.pulse_open) && now - c.move_start >= pulse_) c.pulse_close = c.pulse_open = false;

  c.pressure_ok = false;
  switch (c.state) {
    case ClampState::Unknown:
      if (open_sw) {
        c.state = ClampState::Open;
      } else if (closed_sw) {  // found closed (a restart with a carcass): confirm its pressure
        c.state = ClampState::Closing;
        c.move_start = now;
        c.switch_at = now;
        if (pressure) {
          c.state = ClampState::Closed;
          c.pressure_ok = true;
        }
      }
      return;
    case ClampState::Closing:
      if (!supply_ok_) return set_fault(c, ClampFault::SupplyLow, now);
      if (c.switch_at < 0) {
        if (closed_sw && !open_sw) {
          c.switch_at = now;
        } else {
          if (now - c.move_start > stroke_timeout_) set_fault(c, ClampFault::StrokeTimeout, now);
          return;
        }
      }
      if (!closed_sw) return set_fault(c, ClampFault::SensorDisagree, now);
      if (pressure) {
        c.state = ClampState::Closed;
        c.pressure_ok = true;
      } else if (now - c.switch_at > settle_) {
        set_fault(c, ClampFault::PressureLow, now);
      }
      return;
    case ClampState::Closed:
      if (!supply_ok_) return set_fault(c, ClampFault::SupplyLow, now);
      if (!closed_sw || open_sw) return set_fault(c, ClampFault::SensorDisagree, now);
      if (!pressure) return set_fault(c, ClampFault::PressureLow, now);
      c.pressure_ok = true;
      return;
    case ClampState::Opening:
      if (!supply_ok_) return set_fault(c, ClampFault::SupplyLow, now);
      if (open_sw && !closed_sw) {
        c.state = ClampState::Open;
      } else if (now - c.move_start > stroke_timeout_) {
        set_fault(c, ClampFault::StrokeTimeout, now);
      }
      return;
    case ClampState::Open:
      if (closed_sw || !open_sw) set_fault(c, ClampFault::SensorDisagree, now);
      return;
    case ClampState::Fault:
      return;
  }
}

}  // namespace ovicut::drivers
