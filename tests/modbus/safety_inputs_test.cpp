// SafetyInputs: debounce, the unknown state with the terminal unreachable,
// motion permission (I1) and terminal lost (I6); and over the simulator.
#include <gtest/gtest.h>

#include "drivers/safety/safety_inputs.hpp"
#include "sim_rig.hpp"

namespace ovicut {
namespace {

using drivers::SignalState;
using hal::ms_to_ns;

drivers::VtInputs healthy(hal::Nanos t) {
  drivers::VtInputs in;
  in.valid = true;
  in.stamp = t;
  in.estop_ok = in.guard_ok = true;
  return in;
}

TEST(SafetyInputs, UnknownUntilStableForTheDebounceTime) {
  drivers::SafetyInputs s(config::SafetyConfig{});  // 20 ms
  EXPECT_EQ(s.estop(), SignalState::Unknown);
  EXPECT_FALSE(s.motion_permitted());
  for (int t = 0; t < 20; t += 4) {
    s.step(ms_to_ns(t), healthy(ms_to_ns(t)));
    EXPECT_EQ(s.estop(), SignalState::Unknown) << t;
    EXPECT_FALSE(s.motion_permitted()) << t;
  }
  s.step(ms_to_ns(20), healthy(ms_to_ns(20)));
  EXPECT_EQ(s.estop(), SignalState::Healthy);
  EXPECT_EQ(s.guard(), SignalState::Healthy);
  EXPECT_EQ(s.cutter(), SignalState::Tripped);  // cutter input off: not running
  EXPECT_FALSE(s.cutter_running());
  EXPECT_TRUE(s.motion_permitted());
  EXPECT_FALSE(s.terminal_lost());
}

TEST(SafetyInputs, AGlitchShorterThanTheDebounceBlocksMotionButRaisesNoTrip) {
  drivers::SafetyInputs s(config::SafetyConfig{});
  hal::Nanos t = 0;
  for (; t <= ms_to_ns(40); t += ms_to_ns(4)) s.step(t, healthy(t));
  ASSERT_TRUE(s.motion_permitted());
  auto glitch = healthy(t);
  glitch.estop_ok = false;
  for (int k = 0; k < 3; ++k, t += ms_to_ns(4)) {  // 12 ms off
    s.step(t, glitch);
    EXPECT_FALSE(s.motion_permitted()) << "permission drops at once";
    EXPECT_EQ(s.estop(), SignalState::Healthy) << "no trip before the debounce";
  }
  s.step(t, healthy(t));
  EXPECT_TRUE(s.motion_permitted());
  EXPECT_FALSE(s.estop_tripped());
}

// interfaces.md: every digital input is debounced (20 ms), carcass present too.
TEST(SafetyInputs, CarcassPresentIsDebounced) {
  drivers::SafetyInputs s(config::SafetyConfig{});
  auto in = healthy(0);
  in.carcass_present = true;
  s.step(0, in);
  EXPECT_TRUE(s.carcass_present()) << "the first valid sample is taken as it is";
  hal::Nanos t = ms_to_ns(4);
  auto gone = in;
  gone.carcass_present = false;
  for (int k = 0; k < 4; ++k, t += ms_to_ns(4)) {  // 16 ms: shorter than the debounce
    s.step(t, gone);
    EXPECT_TRUE(s.carcass_present()) << k;
  }
  s.step(t, in);
  t += ms_to_ns(4);
  EXPECT_TRUE(s.carcass_present());
  const hal::Nanos t0 = t;
  for (; t < t0 + ms_to_ns(20); t += ms_to_ns(4)) {
    s.step(t, gone);
    EXPECT_TRUE(s.carcass_present());
  }
  s.step(t0 + ms_to_ns(20), gone);
  EXPECT_FALSE(s.carcass_present()) << "absent for the debounce time";
  drivers::VtInputs invalid;
  s.step(t0 + ms_to_ns(24), invalid);
  EXPECT_FALSE(s.carcass_present());
}

TEST(SafetyInputs, ASustainedTripIsDeclaredAfterTheDebounce) {
  config::SafetyConfig cfg;
  cfg.debounce_ms = 30;
  drivers::SafetyInputs s(cfg);
  hal::Nanos t = 0;
  for (; t <= ms_to_ns(40); t += ms_to_ns(2)) s.step(t, healthy(t));
  auto open = healthy(t);
  open.guard_ok = false;
  const hal::Nanos t0 = t;
  while (!s.guard_open() && t < t0 + ms_to_ns(100)) {
    s.step(t, open);
    t += ms_to_ns(2);
  }
  ASSERT_TRUE(s.guard_open());
  EXPECT_EQ(t - ms_to_ns(2) - t0, ms_to_ns(30));
  EXPECT_FALSE(s.motion_permitted());
  EXPECT_EQ(s.estop(), SignalState::Healthy);
}

TEST(SafetyInputs, TerminalUnreachableIsUnknownAndHoldsNotEstop) {
  drivers::SafetyInputs s(config::SafetyConfig{});
  hal::Nanos t = 0;
  for (; t <= ms_to_ns(40); t += ms_to_ns(4)) s.step(t, healthy(t));
  ASSERT_TRUE(s.motion_permitted());
  drivers::VtInputs lost;  // valid = false
  lost.estop_ok = true;    // stale values must not count
  s.step(t, lost);
  EXPECT_EQ(s.estop(), SignalState::Unknown);
  EXPECT_EQ(s.guard(), SignalState::Unknown);
  EXPECT_FALSE(s.motion_permitted());  // I1
  EXPECT_TRUE(s.terminal_lost());      // I6: hold
  EXPECT_FALSE(s.estop_tripped());     // not an E-stop
  // Back: unknown again until stable for the debounce time.
  t += ms_to_ns(4);
  s.step(t, healthy(t));
  EXPECT_FALSE(s.terminal_lost());
  EXPECT_EQ(s.estop(), SignalState::Unknown);
  EXPECT_FALSE(s.motion_permitted());
  t += ms_to_ns(20);
  s.step(t, healthy(t));
  EXPECT_TRUE(s.motion_permitted());
}

TEST(SafetyInputsSim, EstopGuardAndConnectionDropFromTheSimulator) {
  test::SimRig r;
  ASSERT_TRUE(r.run_until([&] { return r.safety.motion_permitted(); }, ms_to_ns(100)));
  r.model.inject(sim::VtFault::Estop, r.now());
  ASSERT_TRUE(r.run_until([&] { return !r.safety.motion_permitted(); }, ms_to_ns(20)));
  const hal::Nanos t0 = r.now();
  ASSERT_TRUE(r.run_until([&] { return r.safety.estop_tripped(); }, ms_to_ns(100)));
  EXPECT_GE(r.now() - t0, ms_to_ns(16));
  r.model.clear(sim::VtFault::Estop);
  ASSERT_TRUE(r.run_until([&] { return r.safety.motion_permitted(); }, ms_to_ns(100)));
  r.model.inject(sim::VtFault::GuardOpen, r.now());
  ASSERT_TRUE(r.run_until([&] { return r.safety.guard_open(); }, ms_to_ns(100)));
  r.model.clear(sim::VtFault::GuardOpen);
  ASSERT_TRUE(r.run_until([&] { return r.safety.motion_permitted(); }, ms_to_ns(100)));
  r.model.inject(sim::VtFault::ConnectionDrop, r.now());
  ASSERT_TRUE(r.run_until([&] { return r.safety.terminal_lost(); }, ms_to_ns(20)));
  EXPECT_FALSE(r.safety.motion_permitted());
  EXPECT_EQ(r.safety.estop(), SignalState::Unknown);
}

TEST(SafetyInputsSim, CutterRunningFollowsItsCoilAndCutterFaultKeepsItOff) {
  test::SimRig r;
  r.out.cutter_on = true;
  ASSERT_TRUE(r.run_until([&] { return r.safety.cutter_running(); }, ms_to_ns(300)));
  r.out.cutter_on = false;
  ASSERT_TRUE(r.run_until([&] { return r.safety.cutter() == SignalState::Tripped; }, ms_to_ns(300)));
  r.model.inject(sim::VtFault::CutterFault, r.now());
  r.out.cutter_on = true;
  EXPECT_FALSE(r.run_until([&] { return r.safety.cutter_running(); }, ms_to_ns(500)));
}

}  // namespace
}  // namespace ovicut
