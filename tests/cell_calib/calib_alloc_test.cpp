// No heap allocation in the control cycle over a whole calibration run
//: 20 pose pairs, both robots, the scanner, the solve handed to
// the worker's thread. Counted at the malloc level on the cycle's thread only
// (the worker, render and I/O threads beside it may allocate).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "alloc_counter.hpp"
#include "app/simulation/sim_cell.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {
void arm() { test::AllocCounter::arm_this_thread(); }
void disarm() { test::AllocCounter::disarm_this_thread(); }
}  // namespace

TEST(CalibrationAllocation, NoneInTheCycleOverACalibrationRun) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  const auto cfg = config::load_embedded_sim();
  const auto dir = std::filesystem::temp_directory_path() / ("ovicut-calib-alloc-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  simulation::SimRunOptions o;
  o.calibrate = true;
  o.carcasses = 0;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.calibration_file = (dir / "calib.json").string();
  o.before_cycle = arm;
  o.after_cycle = disarm;
  simulation::SimCell sim(cfg, o);
  test::AllocCounter::reset();
  const auto r = sim.run();
  EXPECT_EQ(r.end_state, "Complete");
  EXPECT_EQ(sim.cell().calibrations_done(), 1u);
  EXPECT_GT(r.steps, 5000u);
  EXPECT_EQ(test::AllocCounter::allocations(), 0u)
      << test::AllocCounter::bytes() << " bytes over " << r.steps << " cycles";
  std::filesystem::remove_all(dir);
}
