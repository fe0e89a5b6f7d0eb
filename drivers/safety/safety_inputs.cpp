#include "drivers/safety/safety_inputs.hpp"

namespace ovicut::drivers {

const char* to_string(SignalState s) {
  switch (s) {
    case SignalState::Unknown:
      return "unknown";
    case SignalState::Healthy:
      return "healthy";
    case SignalState::Tripped:
      return "tripped";
  }
  return "?";
}

void Debouncer::step(hal::Nanos now, bool valid, bool raw) {
  if (!valid) {
    if (state_ != SignalState::Unknown) changed_at_ = now;
    state_ = SignalState::Unknown;
    have_candidate_ = false;
    raw_ = false;
    return;
  }
  raw_ = raw;
  if (!have_candidate_ || raw != candidate_) {
    have_candidate_ = true;
    candidate_ = raw;
    since_ = now;
  }
  const SignalState target = candidate_ ? SignalState::Healthy : SignalState::Tripped;
  if (state_ != target && now - since_ >= debounce_) {
    state_ = target;
    changed_at_ = now;
  }
}

SafetyInputs::SafetyInputs(const config::SafetyConfig& cfg)
    : estop_(hal::ms_to_ns(cfg.debounce_ms)),
      guard_(hal::ms_to_ns(cfg.debounce_ms)),
      cutter_(hal::ms_to_ns(cfg.debounce_ms)),
      carcass_(hal::ms_to_ns(cfg.debounce_ms)) {}

void SafetyInputs::step(hal::Nanos now, const VtInputs& in) {
  valid_ = in.valid;
  estop_.step(now, in.valid, in.estop_ok);
  guard_.step(now, in.valid, in.guard_ok);
  cutter_.step(now, in.valid, in.cutter_running);
  carcass_.step(now, in.valid, in.carcass_present);
}

bool SafetyInputs::motion_permitted() const {
  return valid_ && estop_.state() == SignalState::Healthy && guard_.state() == SignalState::Healthy && estop_.raw() &&
         guard_.raw();
}

}  // namespace ovicut::drivers
