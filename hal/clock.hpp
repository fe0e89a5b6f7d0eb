#pragma once
// Clock: monotonic time for the control cycle and the drivers, injectable so
// tests and the simulator drive time by hand (no test sleeps).
//
// Contract: now() is monotonic non-decreasing, in nanoseconds since an
// arbitrary epoch (never wall-clock time). It never fails and never allocates.
#include <cstdint>

namespace ovicut::hal {

using Nanos = std::int64_t;

constexpr Nanos ms_to_ns(std::int64_t ms) { return ms * 1'000'000; }
constexpr Nanos us_to_ns(std::int64_t us) { return us * 1'000; }
constexpr double ns_to_s(Nanos ns) { return static_cast<double>(ns) * 1e-9; }

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual Nanos now() const = 0;
};

// CLOCK_MONOTONIC.
class SystemClock final : public Clock {
 public:
  [[nodiscard]] Nanos now() const override;
};

// A clock that only moves when told to: tests and simulated time.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Nanos start = 0) : t_(start) {}
  [[nodiscard]] Nanos now() const override { return t_; }
  void set(Nanos t) {
    if (t > t_) t_ = t;
  }
  void advance(Nanos dt) {
    if (dt > 0) t_ += dt;
  }

 private:
  Nanos t_;
};

}  // namespace ovicut::hal
