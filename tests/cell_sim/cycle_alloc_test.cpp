// No heap allocation in the control cycle over whole carcass cycles, counted
// at the malloc level on the cycle's thread (the render, planner and I/O
// threads beside it may allocate within their reserved bounds).
#include "alloc_counter.hpp"
#include "sim_fixture.hpp"

using namespace ovicut;

namespace {
void arm() { test::AllocCounter::arm_this_thread(); }
void disarm() { test::AllocCounter::disarm_this_thread(); }

}  // namespace

// A whole cycle to the plan (the plans are refused today, issue 5): clamping,
// 25 scans, planning off the cycle's thread, the hold.
TEST(CycleAllocation, NoneOverACycleToThePlan) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  const auto cfg = config::load_embedded_sim();
  cli::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = cli::SimValveTerminal::InProcess;
  o.progress = false;
  o.before_cycle = arm;
  o.after_cycle = disarm;
  cli::SimCell sim(cfg, o);
  test::AllocCounter::reset();
  const auto r = sim.run();
  ASSERT_EQ(r.carcasses.size(), 1u) << r.end_state;
  EXPECT_GT(r.steps, 10000u);
  EXPECT_EQ(test::AllocCounter::allocations(), 0u)
      << test::AllocCounter::bytes() << " bytes over " << r.steps << " cycles";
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
