// No heap allocation in the control cycle over whole carcass cycles, counted
// at the malloc level on the cycle's thread (the render, planner and I/O
// threads beside it may allocate within their reserved bounds).
#include <cstdio>

#include "alloc_counter.hpp"
#include "app/runtime/memory_lock.hpp"
#include "sim_fixture.hpp"

using namespace ovicut;

namespace {
void arm() { test::AllocCounter::arm_this_thread(); }
void disarm() { test::AllocCounter::disarm_this_thread(); }

}  // namespace

// Two whole carcass cycles: clamping, 25 scans, planning off the cycle's
// thread, seven cuts, park, sterilise, unclamp, the next carcass, the stop.
TEST(CycleAllocation, NoneOverWholeCarcassCycles) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 2;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.before_cycle = arm;
  o.after_cycle = disarm;
  simulation::SimCell sim(cfg, o);
  test::AllocCounter::reset();
  const auto r = sim.run();
  ASSERT_EQ(r.carcasses.size(), 2u) << r.end_state;
  EXPECT_TRUE(r.carcasses[0].completed);
  EXPECT_TRUE(r.carcasses[1].completed);
  EXPECT_GT(r.steps, 50000u);
  EXPECT_EQ(test::AllocCounter::allocations(), 0u)
      << test::AllocCounter::bytes() << " bytes over " << r.steps << " cycles";
}

// Peak memory (VmHWM, the whole process: cycle, planner, render threads) is
// reached with the first carcass and does not grow over the next nineteen.
// As `ovicut sim` and `ovicut run` do, the process locks its memory first:
// without it the touched pages of the reserved tables grow as carcasses of
// other sizes and places touch others (measured: 100 MB after carcass 1, 114
// MB from carcass 6 on), bounded but not constant.
TEST(CycleMemory, PeakAfterCarcassTwentyEqualsCarcassOne) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "sanitizer shadow memory distorts the process's peak";
  if (auto m = app::lock_process_memory(); !m) GTEST_SKIP() << "cannot lock memory here: " << m.error();
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 20;
  // Twenty carcasses that all plan: the planner refuses a foreleg tip whose
  // band is not seen whole (docs/planning.md), which holds the cell (the
  // PLAN_REJECTED tests' subject); carcass 6 of seed 1 is one. This test is
  // about memory, so its carcasses come from seed 3, whose twenty all plan.
  o.seed = 3;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  std::vector<long> peak_kb;  // after each carcass
  std::size_t seen = 0;
  o.on_step = [&](simulation::SimCell& s) {
    const std::size_t done = s.cell().carcasses_completed();
    if (done > seen) {
      seen = done;
      peak_kb.push_back(test::vm_hwm_kb());
    }
  };
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  ASSERT_EQ(r.carcasses.size(), 20u) << r.end_state;
  for (const auto& c : r.carcasses) EXPECT_TRUE(c.completed) << "carcass " << c.id;
  ASSERT_EQ(peak_kb.size(), 20u);
  ASSERT_GT(peak_kb[0], 0);
  std::printf("VmHWM after each carcass, kB:");
  for (long k : peak_kb) std::printf(" %ld", k);
  std::printf("\n");
  // Page-granular noise of the allocator's arenas, no growth per carcass.
  EXPECT_LE(peak_kb[19] - peak_kb[0], 1024) << "peak grew from " << peak_kb[0] << " kB to " << peak_kb[19] << " kB";
}

// The counter must see an allocation made inside the armed cycle.
TEST(CycleAllocation, CounterSeesACycleAllocation) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  test::AllocCounter::reset();
  arm();
  auto* p = new std::vector<int>(1000);
  disarm();
  delete p;
  EXPECT_GE(test::AllocCounter::allocations(), 1u);
}
