#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "alloc_counter.hpp"

using ovicut::test::AllocCounter;
using ovicut::test::AllocScope;

namespace {
// Escapes through a global so the optimiser cannot elide the malloc/free pair.
void* volatile g_sink = nullptr;
}  // namespace

// The counter itself must see both a C malloc and a C++ new.
TEST(AllocCounter, CountsMallocAndNew) {
  if (!AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  AllocScope scope;
  g_sink = std::malloc(64);
  std::free(g_sink);
  auto* v = new std::vector<int>(100);
  g_sink = v;
  delete v;
  EXPECT_GE(scope.allocations(), 3u);
}

TEST(AllocCounter, ZeroWhenNothingAllocates) {
  if (!AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  int sum = 0;
  AllocScope scope;
  for (int i = 0; i < 100; ++i) sum += i;
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(sum, 4950);
}
