#include "hal/clock.hpp"

#include <ctime>

namespace ovicut::hal {
Nanos SystemClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Nanos>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace ovicut::hal
