#pragma once
// SafetyInputs: the E-stop chain, the guard (and light curtain) and the
// cutter-running input as read from the valve terminal, debounced. ovicut is
// not the safety system (cell.md): it reads the safety state so that it never
// asks for what the safety system would have to stop.
//
// Each signal is tri-state:
//   Unknown  at start, and whenever the inputs are invalid (terminal
//            unreachable or stale); after the terminal comes back a signal
//            stays Unknown until its input has been stable for debounce_ms.
//   Healthy  the input has read healthy (on) for debounce_ms.
//   Tripped  the input has read not healthy (off) for debounce_ms.
// For cutter_running, Healthy means the running input is on.
//
// motion_permitted() (I1): E-stop chain and guard both Healthy AND both raw
// inputs healthy in the latest sample: a trip withdraws permission at once,
// the debounced state (and its alarm) follows after debounce_ms, so a 5 ms
// glitch blocks motion for 5 ms without raising ESTOP.
// terminal_lost() (I6): the latest inputs were invalid; the cell holds (this
// is not an E-stop: estop() is Unknown, not Tripped).
//
// carcass_present(): the carcass-present input through an InputDebouncer
// (input_debouncer.hpp); false while the inputs are invalid.
//
// step() is allocation-free; time is the caller's (monotonic ns).
#include <array>
#include <cstdint>

#include "config/cell_config.hpp"
#include "drivers/safety/input_debouncer.hpp"
#include "drivers/valve_terminal/process_image.hpp"
#include "hal/clock.hpp"

namespace ovicut::drivers {

enum class SignalState : std::uint8_t { Unknown, Healthy, Tripped };
const char* to_string(SignalState s);

// One debounced boolean input.
class Debouncer {
 public:
  explicit Debouncer(hal::Nanos debounce) : debounce_(debounce) {}
  void step(hal::Nanos now, bool valid, bool raw);
  [[nodiscard]] SignalState state() const { return state_; }
  [[nodiscard]] bool raw() const { return raw_; }
  [[nodiscard]] hal::Nanos changed_at() const { return changed_at_; }  // time of the last state change

 private:
  hal::Nanos debounce_;
  SignalState state_ = SignalState::Unknown;
  bool have_candidate_ = false;
  bool candidate_ = false;
  bool raw_ = false;
  hal::Nanos since_ = 0;
  hal::Nanos changed_at_ = 0;
};

class SafetyInputs {
 public:
  explicit SafetyInputs(const config::SafetyConfig& cfg);

  void step(hal::Nanos now, const VtInputs& in);

  [[nodiscard]] SignalState estop() const { return estop_.state(); }
  [[nodiscard]] SignalState guard() const { return guard_.state(); }
  [[nodiscard]] SignalState cutter() const { return cutter_.state(); }
  [[nodiscard]] bool cutter_running() const { return cutter_.state() == SignalState::Healthy; }
  [[nodiscard]] bool motion_permitted() const;
  [[nodiscard]] bool terminal_lost() const { return !valid_; }
  [[nodiscard]] bool estop_tripped() const { return estop_.state() == SignalState::Tripped; }
  [[nodiscard]] bool guard_open() const { return guard_.state() == SignalState::Tripped; }
  [[nodiscard]] bool carcass_present() const { return valid_ && carcass_.value(); }

 private:
  Debouncer estop_, guard_, cutter_;
  InputDebouncer carcass_;
  bool valid_ = false;
};

}  // namespace ovicut::drivers
