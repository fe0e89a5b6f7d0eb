// forward/inverse and the selection functions allocate nothing on the heap
// (they run in the control cycle's reachability checks).
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "kin_test_util.hpp"

namespace ovicut::kin {
namespace {

TEST(KinAlloc, NoHeapAllocation) {
  if (!ovicut::test::AllocCounter::available())
    GTEST_SKIP() << "malloc counting unavailable in this build (sanitizers own malloc)";
  std::mt19937_64 rng(31);
  const auto arms = test::abb_arms();
  std::array<Joints, 64> qs{};
  for (auto& q : qs) q = test::random_joints(rng, arms[1].lim);
  double sink = 0;
  std::size_t allocs = 0;
  {
    ovicut::test::AllocScope scope;
    for (const auto& arm : arms) {
      for (const Joints& q : qs) {
        const Pose e = forward(arm.p, q);
        const IkSolutions s = inverse(arm.p, e);
        sink += s.q[0][0] + wrist_centre(arm.p, q).x();
        const auto b = inverse_branch(arm.p, arm.lim, e, 3, q);
        const auto n = inverse_nearest(arm.p, arm.lim, e, q);
        if (b) sink += (*b)[1];
        if (n) sink += n->q[2] + robconf(n->q, n->branch)[3] + motion_time_s(q, n->q, irb6700_200_260_speeds());
      }
    }
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0U);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(KinAlloc, CounterSeesAnAllocation) {
  // The counter itself works in this binary (so a zero above means something).
  if (!ovicut::test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable";
  std::size_t allocs = 0;
  {
    ovicut::test::AllocScope scope;
    auto* v = new std::vector<double>(100);
    allocs = scope.allocations();
    delete v;
  }
  EXPECT_GT(allocs, 0U);
}

}  // namespace
}  // namespace ovicut::kin
