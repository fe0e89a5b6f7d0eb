// trigger()/poll()/acknowledge() on the calling thread allocate nothing: the
// I/O thread writes into the caller's reserved buffer.
#include <gtest/gtest.h>

#include <cstring>

#include "alloc_counter.hpp"
#include "scanner_link_rig.hpp"

using namespace ovicut;

TEST(ScannerLinkAllocation, NoneOnTheCallingThread) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  sim::ScannerBridgeServer server;
  auto p = server.start();
  ASSERT_TRUE(p) << std::strerror(p.error());
  server.set_cloud_source(test::cloud_of(20000));
  server.set_target(Pose{});
  test::ConfiguredLink scanner(test::fast_options(*p));
  cloud::PointCloud cloud(20000);
  cloud::PointCloud small(10);
  ASSERT_EQ(test::scan_once(scanner, cloud), hal::ScanState::Ready);  // connected, warm

  int ready = 0, failed = 0;
  test::AllocCounter::reset();
  test::AllocCounter::arm_this_thread();
  for (int i = 0; i < 6; ++i) {
    const bool target = i % 3 == 2;
    const bool ok = target ? scanner.trigger_target() : scanner.trigger(i % 3 == 1 ? small : cloud);
    if (!ok) break;
    const hal::ScanState st = test::wait_done(scanner);  // poll() and nanosleep, bounded
    if (st == hal::ScanState::Ready) ++ready;
    if (st == hal::ScanState::Failed) ++failed;
    scanner.acknowledge();
  }
  test::AllocCounter::disarm_this_thread();
  EXPECT_EQ(test::AllocCounter::allocations(), 0u);
  EXPECT_EQ(ready, 4);
  EXPECT_EQ(failed, 2);  // the small buffer: capacity exceeded
}
