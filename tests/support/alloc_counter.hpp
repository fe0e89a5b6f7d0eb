#pragma once
// Heap allocations counted at the malloc level (C libraries such as libmodbus call
// malloc directly, invisible to an operator-new counter). The test binary that
// links ovicut_test_support replaces malloc/calloc/realloc/free with wrappers
// around glibc's __libc_* functions. Under the sanitizers, which own malloc,
// counting is unavailable: tests must check available() and GTEST_SKIP with a
// message saying so, never pass silently.
#include <cstddef>

namespace ovicut::test {

struct AllocCounter {
  static bool available();
  // Counting is per process and only while armed, so set-up can allocate freely.
  static void arm();
  static void disarm();
  // Counts only the calling thread's allocations while armed (the control
  // cycle's, not those of the I/O, render or planner threads beside it).
  static void arm_this_thread();
  static void disarm_this_thread();
  static std::size_t allocations();  // malloc/calloc/realloc calls while armed
  static std::size_t bytes();        // bytes requested while armed
  static void reset();
};

// RAII: counts allocations in its scope.
class AllocScope {
 public:
  AllocScope() {
    AllocCounter::reset();
    AllocCounter::arm();
  }
  ~AllocScope() { AllocCounter::disarm(); }
  AllocScope(const AllocScope&) = delete;
  AllocScope& operator=(const AllocScope&) = delete;
  [[nodiscard]] std::size_t allocations() const { return AllocCounter::allocations(); }
};

}  // namespace ovicut::test
