#pragma once
// InputDebouncer: one digital input of the valve terminal (a limit switch,
// carcass present) with the input debounce of interfaces.md (20 ms default,
// [safety] debounce_ms). The debounced value follows the raw input only
// after the raw input has held the new value for the debounce time: a bounce
// shorter than that never shows. The first valid sample sets the value
// directly (at start-up, and after the inputs were invalid: the driver
// using it has then faulted or re-reads anyway), so a reading is never
// delayed at start. Invalid inputs forget the value (false).
//
// The three safety signals use the tri-state Debouncer (safety_inputs.hpp),
// which stays Unknown until a first stable period: there an unconfirmed
// E-stop or guard must not read healthy.
//
// step() is allocation-free; time is the caller's (monotonic ns).
#include "hal/clock.hpp"

namespace ovicut::drivers {

class InputDebouncer {
 public:
  explicit InputDebouncer(hal::Nanos debounce) : debounce_(debounce) {}
  void step(hal::Nanos now, bool valid, bool raw) {
    if (!valid) {
      known_ = pending_ = value_ = false;
      return;
    }
    if (!known_ || raw == value_) {
      known_ = true;
      value_ = raw;
      pending_ = false;
      return;
    }
    if (!pending_) {
      pending_ = true;
      since_ = now;
    }
    if (now - since_ >= debounce_) {
      value_ = raw;
      pending_ = false;
    }
  }
  [[nodiscard]] bool value() const { return value_; }
  [[nodiscard]] hal::Nanos debounce() const { return debounce_; }

 private:
  hal::Nanos debounce_;
  hal::Nanos since_ = 0;
  bool known_ = false, pending_ = false, value_ = false;
};

}  // namespace ovicut::drivers
