// No heap allocation in RobotLink::step, the RobotSimulator or the virtual
// bus once they run: a whole cycle of commands and a path download counted
// at the malloc level.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "rig.hpp"

namespace ovicut::test {
namespace {

TEST(RobotLinkAlloc, NoAllocationAfterStartUp) {
  if (!AllocCounter::available()) GTEST_SKIP() << "allocation counter unavailable (sanitizer build)";
  Rig r;
  ASSERT_TRUE(r.connect());
  const auto path = test_path(r.rcfg, 40);
  sim::CanFaults f;
  f.corrupt_p = 0.01;
  f.duplicate_p = 0.01;
  r.bus.set_faults(1, f);
  std::size_t done = 0;
  {
    AllocScope scope;
    for (int carcass = 0; carcass < 3; ++carcass) {
      ASSERT_TRUE(r.link.go_scan_pose(carcass % 3));
      for (int i = 0; i < 3000 && !(r.link.status().in_position && r.link.status().target == carcass % 3 &&
                                    !r.link.status().busy && r.link.status().flange_valid);
           ++i)
        r.tick();
      ASSERT_TRUE(r.link.park());
      for (int i = 0; i < 3000 && !(r.link.status().in_safe_zone && !r.link.status().busy); ++i) r.tick();
      ASSERT_TRUE(r.link.download_path(carcass, path));
      for (int i = 0; i < 2000 && r.link.download_state() == drivers::DownloadState::Sending; ++i) r.tick();
      ASSERT_EQ(r.link.download_state(), drivers::DownloadState::Acked);
      ASSERT_TRUE(r.link.run_path(carcass));
      for (int i = 0; i < 10000 && !(r.link.status().path_done && !r.link.status().busy); ++i) r.tick();
      ASSERT_TRUE(r.link.status().path_done);
      ASSERT_TRUE(r.link.sterilise(200));
      for (int i = 0; i < 5000 && !(r.link.status().in_safe_zone && !r.link.status().busy &&
                                    r.link.command_state() == drivers::CommandState::Accepted);
           ++i)
        r.tick();
      ++done;
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_EQ(done, 3u);
}

}  // namespace
}  // namespace ovicut::test
