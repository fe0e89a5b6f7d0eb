// ClampBank alone, stepped on inputs given by hand (no terminal, no bus):
// the input debounce, switches that change unasked, invalid inputs and low
// supply at start. The strokes against the simulated terminal:
// clamp_bank_test.cpp.
#include <gtest/gtest.h>

#include "drivers/clamp_bank/clamp_bank.hpp"
#include "config/cell_config.hpp"
#include "hal/clock.hpp"

namespace ovicut {
namespace {

using drivers::ClampFault;
using drivers::ClampState;
using hal::ms_to_ns;

drivers::VtInputs healthy_open(hal::Nanos t) {
  drivers::VtInputs in;
  in.valid = true;
  in.stamp = t;
  in.clamp_open[0] = in.clamp_open[1] = true;
  in.carcass_present = in.estop_ok = in.guard_ok = true;
  in.supply_kpa = 600;
  return in;
}

TEST(ClampBankUnit, SwitchChangingWithNoCommandIsSensorDisagree) {
  config::ValveTerminalConfig cfg;
  drivers::ClampBank b(cfg);
  drivers::VtOutputs out;
  auto in = healthy_open(0);
  b.step(0, in, out);
  ASSERT_EQ(b.state(1), ClampState::Open);
  in.clamp_open[1] = false;  // the open switch drops, nobody asked
  b.step(ms_to_ns(4), in, out);
  EXPECT_EQ(b.state(1), ClampState::Open) << "not before the 20 ms input debounce";
  b.step(ms_to_ns(20), in, out);
  EXPECT_EQ(b.state(1), ClampState::Open);
  b.step(ms_to_ns(24), in, out);
  EXPECT_EQ(b.state(1), ClampState::Fault);
  EXPECT_EQ(b.fault(1), ClampFault::SensorDisagree);
  EXPECT_EQ(b.state(0), ClampState::Open);
}

// interfaces.md: 20 ms input debounce for every digital input. A limit
// switch that bounces for less than that (one 4 ms sample, or 16 ms) raises
// nothing; one that stays changed for the debounce time is a SensorDisagree.
TEST(ClampBankUnit, LimitSwitchBounceShorterThanTheDebounceIsIgnored) {
  config::ValveTerminalConfig cfg;
  drivers::ClampBank b(cfg, 20);
  drivers::VtOutputs out;
  auto in = healthy_open(0);
  hal::Nanos t = 0;
  for (; t <= ms_to_ns(40); t += ms_to_ns(4)) b.step(t, in, out);
  ASSERT_TRUE(b.all_open());
  const auto bounce = [&](int samples, bool closed_switch) {
    auto bad = in;
    if (closed_switch) {
      bad.clamp_closed[0] = true;  // both switches on for a moment
    } else {
      bad.clamp_open[0] = false;  // the open switch drops for a moment
    }
    for (int k = 0; k < samples; ++k, t += ms_to_ns(4)) b.step(t, bad, out);
    for (int k = 0; k < 10; ++k, t += ms_to_ns(4)) b.step(t, in, out);
  };
  bounce(1, false);  // a single sample
  bounce(1, true);
  bounce(4, false);  // 16 ms: shorter than the debounce
  bounce(4, true);
  EXPECT_TRUE(b.all_open());
  EXPECT_FALSE(b.any_fault()) << drivers::to_string(b.fault(0));
  EXPECT_TRUE(b.switch_open(0));
  EXPECT_FALSE(b.switch_closed(0));
  // Longer than the debounce: 6 samples = 24 ms (the fifth, at 20 ms after the change, is where it trips).
  auto bad = in;
  bad.clamp_open[0] = false;
  const hal::Nanos t0 = t;
  for (int k = 0; k < 6; ++k, t += ms_to_ns(4)) b.step(t, bad, out);
  EXPECT_EQ(b.fault(0), ClampFault::SensorDisagree);
  EXPECT_EQ(b.fault_time(0) - t0, ms_to_ns(20));
  EXPECT_EQ(b.state(1), ClampState::Open);
}

TEST(ClampBankUnit, ClosedSwitchIsTakenOnlyAfterTheDebounce) {
  config::ValveTerminalConfig cfg;
  drivers::ClampBank b(cfg, 20);
  drivers::VtOutputs out;
  auto in = healthy_open(0);
  b.step(0, in, out);
  b.command_close();
  b.step(ms_to_ns(4), in, out);
  ASSERT_EQ(b.state(0), ClampState::Closing);
  in.clamp_open[0] = in.clamp_open[1] = false;
  in.clamp_closed[0] = in.clamp_closed[1] = true;
  in.clamp_kpa[0] = in.clamp_kpa[1] = 500;
  b.step(ms_to_ns(500), in, out);
  EXPECT_EQ(b.state(0), ClampState::Closing) << "a closed switch seen once is not yet a stroke";
  b.step(ms_to_ns(516), in, out);
  EXPECT_EQ(b.state(0), ClampState::Closing);
  b.step(ms_to_ns(520), in, out);
  EXPECT_TRUE(b.all_closed());
  EXPECT_FALSE(b.any_fault());
}

TEST(ClampBankUnit, InvalidInputsAtStartStayUnknownButLoseAMovingClamp) {
  config::ValveTerminalConfig cfg;
  drivers::ClampBank b(cfg);
  drivers::VtOutputs out;
  drivers::VtInputs none;  // valid = false
  b.step(0, none, out);
  EXPECT_EQ(b.state(0), ClampState::Unknown);
  EXPECT_FALSE(b.any_fault());
  auto in = healthy_open(ms_to_ns(4));
  b.step(ms_to_ns(4), in, out);
  b.command_close();
  b.step(ms_to_ns(8), in, out);
  EXPECT_TRUE(out.clamp_close[0]);
  b.step(ms_to_ns(12), none, out);
  EXPECT_EQ(b.fault(0), ClampFault::TerminalLost);
  EXPECT_EQ(b.fault(1), ClampFault::TerminalLost);
  EXPECT_FALSE(out.clamp_close[0] || out.clamp_close[1]);
}

TEST(ClampBankUnit, ACommandWithLowSupplyIsSupplyLowAndAnIdleOpenClampIsNot) {
  config::ValveTerminalConfig cfg;
  drivers::ClampBank b(cfg);
  drivers::VtOutputs out;
  auto in = healthy_open(0);
  in.supply_kpa = 300;
  b.step(0, in, out);
  EXPECT_EQ(b.state(0), ClampState::Open);
  EXPECT_FALSE(b.supply_ok());
  b.command_close();
  b.step(ms_to_ns(4), in, out);
  EXPECT_EQ(b.fault(0), ClampFault::SupplyLow);
  EXPECT_FALSE(out.clamp_close[0]);
}

TEST(ClampBankUnit, FoundClosedAtStartIsClosedOnlyWithPressure) {
  config::ValveTerminalConfig cfg;
  drivers::ClampBank b(cfg);
  drivers::VtOutputs out;
  drivers::VtInputs in = healthy_open(0);
  in.clamp_open[0] = in.clamp_open[1] = false;
  in.clamp_closed[0] = in.clamp_closed[1] = true;
  in.clamp_kpa[0] = 560;
  in.clamp_kpa[1] = 100;
  b.step(0, in, out);
  EXPECT_EQ(b.state(0), ClampState::Closed);
  EXPECT_EQ(b.state(1), ClampState::Closing);
  b.step(ms_to_ns(1004), in, out);
  EXPECT_EQ(b.fault(1), ClampFault::PressureLow);
}

// Over real TCP: the I/O thread, the libmodbus master and the server.

}  // namespace
}  // namespace ovicut
