// ClampBank: the normal strokes, every simulator fault reaching the right
// fault state within the configured time (simulated time, VirtualModbusMaster),
// I5 on every cycle, and one case over real TCP. The driver alone, on inputs
// given by hand: clamp_bank_unit_test.cpp.
#include <gtest/gtest.h>

#include <memory>

#include "drivers/clamp_bank/clamp_bank.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"
#include "sim_rig.hpp"
#include "tcp_rig.hpp"

namespace ovicut {
namespace {

using drivers::ClampFault;
using drivers::ClampState;
using hal::ms_to_ns;
using sim::VtFault;
using test::SimRig;

constexpr hal::Nanos kCycle = SimRig::kPeriod;

// Both clamps read at start, closed, returns the time the command was given.
hal::Nanos close_both(SimRig& r) {
  r.cycle();
  EXPECT_TRUE(r.bank.all_open());
  const hal::Nanos t = r.now();
  r.bank.command_close();
  EXPECT_TRUE(r.run_until([&] { return r.bank.all_closed(); }, ms_to_ns(2000)));
  return t;
}

TEST(ClampBankSim, StartsUnknownThenReadsOpen) {
  SimRig r;
  EXPECT_EQ(r.bank.state(0), ClampState::Unknown);
  EXPECT_EQ(r.bank.state(1), ClampState::Unknown);
  r.cycle();
  EXPECT_EQ(r.bank.state(0), ClampState::Open);
  EXPECT_EQ(r.bank.state(1), ClampState::Open);
  EXPECT_TRUE(r.bank.all_open());
  EXPECT_TRUE(r.bank.supply_ok());
}

TEST(ClampBankSim, ClosesWithAPulseSwitchAndPressureThenOpens) {
  SimRig r;
  r.cycle();
  const hal::Nanos t0 = r.now();
  r.bank.command_close();
  r.cycle();
  EXPECT_EQ(r.bank.state(0), ClampState::Closing);
  EXPECT_TRUE(r.out.clamp_close[0] && r.out.clamp_close[1]);
  EXPECT_FALSE(r.out.clamp_open[0] || r.out.clamp_open[1]);
  // The pulse lasts pulse_ms, then both solenoids are off while the bistable valve holds.
  hal::Nanos pulse_end = 0;
  ASSERT_TRUE(r.run_until([&] { return !r.out.clamp_close[0]; }, ms_to_ns(1000)));
  pulse_end = r.now();
  EXPECT_NEAR(static_cast<double>(pulse_end - t0), static_cast<double>(ms_to_ns(200)), static_cast<double>(2 * kCycle));
  ASSERT_TRUE(r.run_until([&] { return r.bank.all_closed(); }, ms_to_ns(2000)));
  const hal::Nanos closed_at = r.now() - t0;
  // Stroke 0.5 s, then 400 of 580 kPa at 580 kPa per 0.25 s: about 0.67 s, plus the bus's cycle delays.
  EXPECT_GT(closed_at, ms_to_ns(500));
  EXPECT_LT(closed_at, ms_to_ns(800));
  EXPECT_TRUE(r.bank.pressure_ok());
  EXPECT_FALSE(r.bank.any_fault());
  r.run_for(ms_to_ns(3000));  // held: pressure watched, nothing trips
  EXPECT_TRUE(r.bank.all_closed());
  EXPECT_GE(r.in.clamp_kpa[0], 570);

  const hal::Nanos t1 = r.now();
  r.bank.command_open();
  r.cycle();
  EXPECT_EQ(r.bank.state(1), ClampState::Opening);
  EXPECT_TRUE(r.out.clamp_open[1]);
  ASSERT_TRUE(r.run_until([&] { return r.bank.all_open(); }, ms_to_ns(2000)));
  EXPECT_GT(r.now() - t1, ms_to_ns(500));
  EXPECT_LT(r.now() - t1, ms_to_ns(600));
  EXPECT_EQ(r.i5_seen, 0);
  EXPECT_EQ(r.model.i5_violations(), 0U);
  EXPECT_EQ(r.model.watchdog_trips(), 0U) << "the heartbeat kept the watchdog quiet";
}

// One fault of the simulator, the command that meets it, and what the bank must say by when.
struct FaultCase {
  VtFault fault;
  bool inject_when_closed;  // false: armed from the start, then close
  ClampFault expect;
  bool both_clamps;           // the fault reaches clamp 2 too
  hal::Nanos by_min, by_max;  // fault time after the close command (armed) or the injection (closed)
};

class ClampBankFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(ClampBankFault, ReachesTheRightFaultWithinTheConfiguredTime) {
  const FaultCase fc = GetParam();
  SimRig r;
  hal::Nanos t0 = 0;
  if (!fc.inject_when_closed) {
    r.model.inject(fc.fault, 0, 0);
    r.cycle();
    t0 = r.now();
    r.bank.command_close();
  } else {
    close_both(r);
    ASSERT_TRUE(r.bank.all_closed());
    r.run_for(ms_to_ns(500));
    t0 = r.now();
    r.model.inject(fc.fault, t0, 0);
  }
  ASSERT_TRUE(r.run_until([&] { return r.bank.state(0) == ClampState::Fault; }, ms_to_ns(4000)))
      << "no fault; state " << drivers::to_string(r.bank.state(0));
  EXPECT_EQ(r.bank.fault(0), fc.expect) << drivers::to_string(r.bank.fault(0));
  const hal::Nanos after = r.bank.fault_time(0) - t0;
  EXPECT_GE(after, fc.by_min) << "fault too early: " << after;
  EXPECT_LE(after, fc.by_max) << "fault too late: " << after;
  if (fc.both_clamps) {
    r.run_for(ms_to_ns(20));
    EXPECT_EQ(r.bank.fault(1), fc.expect);
  } else {
    r.run_for(ms_to_ns(1500));
    EXPECT_NE(r.bank.state(1), ClampState::Fault) << drivers::to_string(r.bank.fault(1));
  }
  // A faulted clamp never drives its valve.
  r.run_for(ms_to_ns(100));
  EXPECT_FALSE(r.out.clamp_close[0] || r.out.clamp_open[0]);
  EXPECT_EQ(r.i5_seen, 0);
  EXPECT_EQ(r.model.i5_violations(), 0U);
  EXPECT_NE(r.bank.fault(0), ClampFault::None);
}

const auto ms = [](int v) { return ms_to_ns(v); };

INSTANTIATE_TEST_SUITE_P(
    EverySimulatorFault, ClampBankFault,
    ::testing::Values(
        // stroke timeout 1.5 s from the pulse start
        FaultCase{VtFault::ClampStuck, false, ClampFault::StrokeTimeout, false, ms(1500), ms(1500) + 2 * kCycle},
        FaultCase{VtFault::LimitSwitchStuck, false, ClampFault::StrokeTimeout, false, ms(1500), ms(1500) + 2 * kCycle},
        // the closed switch drops with no command: seen after the 20 ms input debounce
        FaultCase{VtFault::LimitSwitchStuck, true, ClampFault::SensorDisagree, false, ms(20), ms(20) + 3 * kCycle},
        FaultCase{VtFault::BothSwitchesOn, false, ClampFault::SensorDisagree, false, 0, ms(20) + 3 * kCycle},
        FaultCase{VtFault::BothSwitchesOn, true, ClampFault::SensorDisagree, false, ms(20), ms(20) + 3 * kCycle},
        // switch at 0.5 s (+ 20 ms debounce), then settle 1 s without pressure
        FaultCase{VtFault::PressureLoss, false, ClampFault::PressureLow, false, ms(1520), ms(1520) + 6 * kCycle},
        // 580 -> 400 kPa at 2000 kPa/s: 90 ms
        FaultCase{VtFault::PressureLoss, true, ClampFault::PressureLow, false, ms(80), ms(110)},
        // supply 600 -> 450 kPa in 50 ms
        FaultCase{VtFault::SupplyLoss, true, ClampFault::SupplyLow, true, ms(40), ms(70)},
        FaultCase{VtFault::SupplyLoss, false, ClampFault::SupplyLow, true, ms(30), ms(60)},  // decaying from t = 0
        // the terminal gone: the very next exchange fails
        FaultCase{VtFault::ConnectionDrop, true, ClampFault::TerminalLost, true, 0, 2 * kCycle},
        FaultCase{VtFault::SlowResponses, true, ClampFault::TerminalLost, true, 0, 2 * kCycle},
        FaultCase{VtFault::ConnectionDrop, false, ClampFault::TerminalLost, true, 0, 2 * kCycle}),
    [](const ::testing::TestParamInfo<FaultCase>& i) {
      return std::string(sim::to_string(i.param.fault)) + (i.param.inject_when_closed ? "_when_closed" : "_on_close");
    });

TEST(ClampBankSim, ResetFaultsRereadsTheSwitchesAndWorksAgain) {
  SimRig r;
  r.model.inject(VtFault::ClampStuck, 0, 0);
  r.cycle();
  r.bank.command_close();
  ASSERT_TRUE(r.run_until([&] { return r.bank.any_fault(); }, ms_to_ns(2000)));
  EXPECT_EQ(r.bank.first_fault(), ClampFault::StrokeTimeout);
  r.bank.command_close();  // ignored while faulted
  r.cycle();
  EXPECT_FALSE(r.out.clamp_close[0]);
  r.bank.reset_faults();
  EXPECT_EQ(r.bank.state(0), ClampState::Unknown);
  r.cycle();
  EXPECT_EQ(r.bank.state(0), ClampState::Open);  // it never moved
  EXPECT_EQ(r.bank.state(1), ClampState::Closed);
  // Its valve still sits at "close": opening it again pulses even though it reads open,
  // so that freeing the clamp does not let it move by itself.
  r.bank.command_open();
  r.cycle();
  EXPECT_TRUE(r.out.clamp_open[0]);
  ASSERT_TRUE(r.run_until([&] { return r.bank.all_open(); }, ms_to_ns(2000)));
  r.model.clear(VtFault::ClampStuck);
  r.run_for(ms_to_ns(1000));
  EXPECT_TRUE(r.bank.all_open()) << drivers::to_string(r.bank.fault(0));
  r.bank.command_close();
  ASSERT_TRUE(r.run_until([&] { return r.bank.all_closed(); }, ms_to_ns(2000)));
  EXPECT_EQ(r.model.i5_violations(), 0U);
}

TEST(ClampBankSim, FreedStuckClampWithoutRepulseIsSeenMovingBySensorDisagree) {
  SimRig r;
  r.model.inject(VtFault::ClampStuck, 0, 0);
  r.cycle();
  r.bank.command_close();
  ASSERT_TRUE(r.run_until([&] { return r.bank.any_fault(); }, ms_to_ns(2000)));
  r.bank.reset_faults();
  r.cycle();
  ASSERT_EQ(r.bank.state(0), ClampState::Open);
  r.model.clear(VtFault::ClampStuck);  // the spool sits at close: the clamp moves with no command
  ASSERT_TRUE(r.run_until([&] { return r.bank.any_fault(); }, ms_to_ns(200)));
  EXPECT_EQ(r.bank.fault(0), ClampFault::SensorDisagree);
}

TEST(ClampBankSim, ReversalMidStrokeNeverEnergisesBothSolenoids) {
  SimRig r;
  r.cycle();
  for (int k = 0; k < 5; ++k) {  // close, and reverse at various points of the pulse and stroke
    r.bank.command_close();
    r.run_for(ms_to_ns(20 + 60 * k));
    r.bank.command_open();
    r.cycle();
    EXPECT_TRUE(r.out.clamp_open[0]);
    EXPECT_FALSE(r.out.clamp_close[0]);
    ASSERT_TRUE(r.run_until([&] { return r.bank.all_open(); }, ms_to_ns(2000))) << k;
  }
  EXPECT_FALSE(r.bank.any_fault());
  EXPECT_EQ(r.i5_seen, 0);
  EXPECT_EQ(r.model.i5_violations(), 0U);
  EXPECT_EQ(r.bank.i5_violations(), 0U);
}

TEST(ClampBankSim, ConnectionDropMidPulseIsNotReplayedOnReconnect) {
  SimRig r;
  r.cycle();
  r.bank.command_close();
  r.run_for(ms_to_ns(40));  // inside the 200 ms pulse: the close coil is on at the terminal
  ASSERT_TRUE(r.model.coil(r.cfg.valve_terminal.map.clamp1_close));
  r.model.inject(VtFault::ConnectionDrop, r.now());
  ASSERT_TRUE(r.run_until([&] { return r.bank.any_fault(); }, ms_to_ns(100)));
  EXPECT_EQ(r.bank.fault(0), ClampFault::TerminalLost);
  // The terminal's watchdog switches the stranded coil off after 1 s without heartbeat.
  ASSERT_TRUE(r.run_until([&] { return r.model.watchdog_tripped(); }, ms_to_ns(1500)));
  EXPECT_FALSE(r.model.coil(r.cfg.valve_terminal.map.clamp1_close));
  r.model.clear(VtFault::ConnectionDrop);
  r.run_for(ms_to_ns(200));
  EXPECT_FALSE(r.model.watchdog_tripped()) << "the heartbeat resumed";
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(r.model.coil(static_cast<std::uint16_t>(k))) << "coil " << k << " replayed";
  EXPECT_TRUE(r.in.valid);
}

// Pure unit cases on hand-made inputs.
TEST(ClampBankTcp, ClosesAndTimesOutAStuckClampOverLoopback) {
  config::CellConfig cfg;
  sim::ValveTerminalServer server(cfg.valve_terminal.map);
  auto port = server.start();
  ASSERT_TRUE(port.has_value());
  cfg.valve_terminal.port = *port;
  // This case is about the stroke timeout over a real link, not staleness: a
  // loaded 2-core CI machine can starve the I/O thread past 100 ms.
  cfg.valve_terminal.stale_ms = 500;
  hal::SystemClock clock;
  hal::LibmodbusMaster master(drivers::libmodbus_options(cfg.valve_terminal), clock);
  drivers::ValveTerminal vt(master, cfg.valve_terminal, cfg.carcass_id, clock);
  drivers::ClampBank bank(cfg.valve_terminal);
  ASSERT_TRUE(vt.configure().has_value());
  ASSERT_TRUE(vt.start_thread());
  drivers::VtOutputs out;
  int i5 = 0;
  auto cycle = [&] {
    const auto in = vt.inputs();
    bank.step(clock.now(), in, out);
    i5 += (out.clamp_close[0] && out.clamp_open[0]) || (out.clamp_close[1] && out.clamp_open[1]);
    vt.set_outputs(out);
  };
  auto run_until = [&](auto pred, hal::Nanos limit) {
    return test::wait_until(
        [&] {
          cycle();
          return pred();
        },
        limit);
  };
  ASSERT_TRUE(run_until([&] { return bank.all_open(); }, ms_to_ns(2000)));
  const hal::Nanos t0 = clock.now();
  bank.command_close();
  ASSERT_TRUE(run_until([&] { return bank.all_closed() || bank.any_fault(); }, ms_to_ns(3000)));
  ASSERT_TRUE(bank.all_closed()) << drivers::to_string(bank.first_fault());
  EXPECT_GT(clock.now() - t0, ms_to_ns(500));
  EXPECT_TRUE(bank.pressure_ok());

  bank.command_open();
  ASSERT_TRUE(run_until([&] { return bank.all_open(); }, ms_to_ns(3000)));
  server.with_model([](sim::ValveTerminalModel& m) { m.inject(VtFault::ClampStuck, 0, 1); });
  const hal::Nanos t1 = clock.now();
  bank.command_close();
  ASSERT_TRUE(run_until([&] { return bank.state(1) == ClampState::Fault; }, ms_to_ns(4000)));
  EXPECT_EQ(bank.fault(1), ClampFault::StrokeTimeout) << drivers::to_string(bank.fault(1));
  EXPECT_GE(bank.fault_time(1) - t1, ms_to_ns(1500));
  EXPECT_LT(bank.fault_time(1) - t1, ms_to_ns(2000));
  EXPECT_EQ(i5, 0);
  EXPECT_EQ(server.with_model([](sim::ValveTerminalModel& m) { return m.i5_violations(); }), 0U);
  EXPECT_EQ(server.with_model([](sim::ValveTerminalModel& m) { return m.watchdog_trips(); }), 0U);
  vt.stop_thread();
}

}  // namespace
}  // namespace ovicut
