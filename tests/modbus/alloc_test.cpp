// No heap allocation after start-up: ClampBank::step, SafetyInputs::step and
// the ValveTerminal exchange (lockstep on the virtual master, lockstep and
// thread mode over real TCP). The counter is process-wide (malloc level), so
// the TCP cases also cover the libmodbus master, the I/O thread and the
// simulator's server thread.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "alloc_counter.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"
#include "sim_rig.hpp"
#include "tcp_rig.hpp"

namespace ovicut {
namespace {

using hal::ms_to_ns;
using test::AllocCounter;
using test::AllocScope;

#define REQUIRE_COUNTER() \
  if (!AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable under the sanitizers"

TEST(NoAlloc, CounterSeesAnAllocation) {
  REQUIRE_COUNTER();
  AllocScope scope;
  void* volatile p = std::malloc(64);
  std::free(p);
  EXPECT_GE(scope.allocations(), 1U) << "the counter must be able to fail this suite";
}

TEST(NoAlloc, ClampBankSafetyAndLockstepExchangeThroughAFullCycleWithFaults) {
  REQUIRE_COUNTER();
  test::SimRig r;
  r.cycle();
  std::size_t n = 0;
  {
    AllocScope scope;
    r.bank.command_close();
    r.run_for(ms_to_ns(1500));
    r.bank.command_open();
    r.run_for(ms_to_ns(1000));
    r.model.inject(sim::VtFault::ConnectionDrop, r.now());
    r.run_for(ms_to_ns(200));
    r.model.clear(sim::VtFault::ConnectionDrop);
    r.bank.reset_faults();
    r.model.inject(sim::VtFault::PressureLoss, r.now());
    r.bank.command_close();
    r.run_for(ms_to_ns(2000));
    n = scope.allocations();
  }
  EXPECT_TRUE(r.bank.any_fault());
  EXPECT_EQ(n, 0U);
}

TEST(NoAlloc, LibmodbusExchangeOverLoopbackInLockstep) {
  REQUIRE_COUNTER();
  config::CellConfig cfg;
  sim::ValveTerminalServer server(cfg.valve_terminal.map);
  auto port = server.start();
  ASSERT_TRUE(port.has_value());
  cfg.valve_terminal.port = *port;
  hal::SystemClock clock;
  hal::LibmodbusMaster master(drivers::libmodbus_options(cfg.valve_terminal), clock);
  drivers::ValveTerminal vt(master, cfg.valve_terminal, cfg.carcass_id, clock);
  ASSERT_TRUE(vt.configure().has_value());
  const auto first = vt.exchange_once(clock.now());  // connects (start-up)
  ASSERT_TRUE(first) << hal::to_string(first.error().kind);
  drivers::VtOutputs out;
  std::size_t n = 0;
  int ok = 0;
  {
    AllocScope scope;
    for (int k = 0; k < 200; ++k) {
      out.cutter_on = (k / 50) % 2 == 1;
      vt.set_outputs(out);
      ok += vt.exchange_once(clock.now()).has_value() ? 1 : 0;
      (void)vt.inputs();
    }
    n = scope.allocations();
  }
  EXPECT_EQ(ok, 200);
  EXPECT_EQ(n, 0U);
}

TEST(NoAlloc, ThreadModeWhileTheCycleRuns) {
  REQUIRE_COUNTER();
  config::CellConfig cfg;
  sim::ValveTerminalServer server(cfg.valve_terminal.map);
  auto port = server.start();
  ASSERT_TRUE(port.has_value());
  cfg.valve_terminal.port = *port;
  hal::SystemClock clock;
  hal::LibmodbusMaster master(drivers::libmodbus_options(cfg.valve_terminal), clock);
  drivers::ValveTerminal vt(master, cfg.valve_terminal, cfg.carcass_id, clock);
  ASSERT_TRUE(vt.configure().has_value());
  drivers::ClampBank bank(cfg.valve_terminal);
  drivers::SafetyInputs safety(cfg.safety);
  ASSERT_TRUE(vt.start_thread());
  ASSERT_TRUE(test::wait_until([&] { return vt.inputs().valid; }, ms_to_ns(2000)));
  drivers::VtOutputs out;
  std::size_t n = 0;
  const auto before = vt.stats().exchanges;
  {
    AllocScope scope;
    bank.command_close();
    const hal::Nanos end = clock.now() + ms_to_ns(800);
    for (int k = 0; k < 1000 && clock.now() < end; ++k) {
      const auto in = vt.inputs();
      safety.step(clock.now(), in);
      bank.step(clock.now(), in, out);
      vt.set_outputs(out);
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    n = scope.allocations();
  }
  vt.stop_thread();
  EXPECT_GT(vt.stats().exchanges - before, 20U);
  EXPECT_TRUE(bank.all_closed());
  EXPECT_EQ(n, 0U);
}

}  // namespace
}  // namespace ovicut
