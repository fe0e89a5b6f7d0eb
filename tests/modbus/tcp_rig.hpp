#pragma once
// Shared by the tests that talk over 127.0.0.1: a bounded wait (real time is
// the subject of these tests: sockets, timeouts, the terminal's watchdog).
#include <chrono>
#include <thread>

#include "hal/clock.hpp"

namespace ovicut::test {

// Polls pred every 1 ms until it is true or `limit` has passed; returns
// whether it became true. Bounded by construction.
template <typename Pred>
bool wait_until(Pred&& pred, hal::Nanos limit) {
  hal::SystemClock clock;
  const hal::Nanos end = clock.now() + limit;
  while (clock.now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

}  // namespace ovicut::test
