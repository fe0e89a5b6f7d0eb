// ValveTerminal: in thread mode against the real server over 127.0.0.1
// (inputs, outputs, heartbeat and the terminal's watchdog, stale detection,
// reconnect), and in lockstep against the VirtualModbusMaster.
#include <gtest/gtest.h>

#include <memory>

#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"
#include "sim_rig.hpp"
#include "tcp_rig.hpp"

namespace ovicut {
namespace {

using hal::ms_to_ns;
using sim::VtFault;

class VtThread : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_.carcass_id.source = config::CarcassIdSource::Register;
    cfg_.carcass_id.register_address = 1;
    server_ = std::make_unique<sim::ValveTerminalServer>(cfg_.valve_terminal.map);
    auto port = server_->start();
    ASSERT_TRUE(port.has_value());
    cfg_.valve_terminal.port = *port;
    cfg_.valve_terminal.reconnect_max_ms = 300;
    master_ = std::make_unique<hal::LibmodbusMaster>(drivers::libmodbus_options(cfg_.valve_terminal), clock_);
    vt_ = std::make_unique<drivers::ValveTerminal>(*master_, cfg_.valve_terminal, cfg_.carcass_id, clock_);
    ASSERT_TRUE(vt_->configure().has_value());
    ASSERT_TRUE(vt_->start_thread());
    ASSERT_FALSE(vt_->start_thread()) << "one I/O thread only";
  }
  void TearDown() override {
    if (vt_) vt_->stop_thread();
  }
  // The control cycle: keeps setting `out` while waiting for pred.
  template <typename Pred>
  bool cycle_until(const drivers::VtOutputs& out, Pred&& pred, hal::Nanos limit) {
    return test::wait_until(
        [&] {
          vt_->set_outputs(out);
          return pred();
        },
        limit);
  }
  template <typename F>
  auto model(F&& f) {
    return server_->with_model(std::forward<F>(f));
  }

  config::CellConfig cfg_;
  hal::SystemClock clock_;
  std::unique_ptr<sim::ValveTerminalServer> server_;
  std::unique_ptr<hal::LibmodbusMaster> master_;
  std::unique_ptr<drivers::ValveTerminal> vt_;
};

TEST_F(VtThread, InputsReflectTheTerminal) {
  model([](sim::ValveTerminalModel& m) { m.set_carcass_id(4242); });
  ASSERT_TRUE(test::wait_until([&] { return vt_->inputs().valid; }, ms_to_ns(2000)));
  ASSERT_TRUE(test::wait_until([&] { return vt_->inputs().carcass_id == 4242; }, ms_to_ns(1000)));
  const auto in = vt_->inputs();
  EXPECT_TRUE(in.clamp_open[0] && in.clamp_open[1]);
  EXPECT_FALSE(in.clamp_closed[0] || in.clamp_closed[1]);
  EXPECT_TRUE(in.carcass_present && in.estop_ok && in.guard_ok);
  EXPECT_FALSE(in.cutter_running);
  EXPECT_EQ(in.supply_kpa, 600);
  EXPECT_EQ(in.clamp_kpa[0], 0);
  EXPECT_LE(clock_.now() - in.stamp, vt_->stale_after());
  model([](sim::ValveTerminalModel& m) { m.set_guard_ok(false); });
  EXPECT_TRUE(test::wait_until([&] { return !vt_->inputs().guard_ok; }, ms_to_ns(1000)));
}

TEST_F(VtThread, OutputsReachTheCoilsAndTheHeartbeatKeepsTheWatchdogQuiet) {
  drivers::VtOutputs out;
  out.cutter_on = true;
  const auto cutter = cfg_.valve_terminal.map.cutter_on;
  ASSERT_TRUE(cycle_until(
      out, [&] { return model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }); }, ms_to_ns(2000)));
  ASSERT_TRUE(cycle_until(
      out, [&] { return vt_->inputs().cutter_running; }, ms_to_ns(1000)));
  const auto hb0 = vt_->stats().heartbeat;
  // 1.5 s: longer than the terminal's 1 s watchdog.
  EXPECT_FALSE(cycle_until(
      out, [&] { return model([](sim::ValveTerminalModel& m) { return m.watchdog_tripped(); }); }, ms_to_ns(1500)));
  EXPECT_TRUE(model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }));
  EXPECT_EQ(model([](sim::ValveTerminalModel& m) { return m.watchdog_trips(); }), 0U);
  const auto hb1 = vt_->stats().heartbeat;
  // heartbeat_period 50 ms: about 30 changes in 1.5 s
  EXPECT_GE(static_cast<std::uint16_t>(hb1 - hb0), 15);
  out.cutter_on = false;
  EXPECT_TRUE(cycle_until(
      out, [&] { return !model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }); }, ms_to_ns(1000)));
}

TEST_F(VtThread, WatchdogSwitchesTheCoilsOffWhenTheHeartbeatStops) {
  drivers::VtOutputs out;
  out.cutter_on = true;
  const auto cutter = cfg_.valve_terminal.map.cutter_on;
  ASSERT_TRUE(cycle_until(
      out, [&] { return model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }); }, ms_to_ns(2000)));
  vt_->stop_thread();  // the controller dies: coils stay as last written, the heartbeat freezes
  const hal::Nanos t0 = clock_.now();
  EXPECT_FALSE(test::wait_until([&] { return model([](sim::ValveTerminalModel& m) { return m.watchdog_tripped(); }); },
                                ms_to_ns(800)))
      << "the watchdog must wait 1 s";
  EXPECT_TRUE(model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }));
  ASSERT_TRUE(test::wait_until([&] { return model([](sim::ValveTerminalModel& m) { return m.watchdog_tripped(); }); },
                               ms_to_ns(1000)));
  EXPECT_GE(clock_.now() - t0, ms_to_ns(900));
  EXPECT_FALSE(model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }));
}

TEST_F(VtThread, AStalledCycleHasItsCoilsSwitchedOff) {
  drivers::VtOutputs out;
  out.cutter_on = true;
  const auto cutter = cfg_.valve_terminal.map.cutter_on;
  ASSERT_TRUE(cycle_until(
      out, [&] { return model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }); }, ms_to_ns(2000)));
  // No more set_outputs: after stale_ms the I/O thread writes everything off.
  ASSERT_TRUE(test::wait_until([&] { return !model([&](sim::ValveTerminalModel& m) { return m.coil(cutter); }); },
                               ms_to_ns(1000)));
  EXPECT_EQ(model([](sim::ValveTerminalModel& m) { return m.watchdog_trips(); }), 0U) << "heartbeat still runs";
}

TEST_F(VtThread, ConnectionDropMakesInputsStaleAndReconnectRestoresThem) {
  ASSERT_TRUE(test::wait_until([&] { return vt_->inputs().valid; }, ms_to_ns(2000)));
  model([](sim::ValveTerminalModel& m) { m.inject(VtFault::ConnectionDrop); });
  const hal::Nanos t0 = clock_.now();
  ASSERT_TRUE(test::wait_until([&] { return !vt_->inputs().valid; }, ms_to_ns(1000)));
  EXPECT_LE(clock_.now() - t0, vt_->stale_after() + ms_to_ns(100));
  EXPECT_NE(vt_->link_state(), hal::ModbusConnectionState::Connected);
  model([](sim::ValveTerminalModel& m) { m.clear(VtFault::ConnectionDrop); });
  ASSERT_TRUE(test::wait_until([&] { return vt_->inputs().valid; }, ms_to_ns(2000)));
  EXPECT_EQ(vt_->link_state(), hal::ModbusConnectionState::Connected);
  EXPECT_GT(vt_->stats().failures, 0U);
}

TEST_F(VtThread, SlowResponsesMakeInputsInvalid) {
  ASSERT_TRUE(test::wait_until([&] { return vt_->inputs().valid; }, ms_to_ns(2000)));
  model([](sim::ValveTerminalModel& m) { m.inject(VtFault::SlowResponses); });
  ASSERT_TRUE(test::wait_until([&] { return !vt_->inputs().valid; }, ms_to_ns(1000)));
  // It stays invalid while the fault lasts (no sample is ever fresh).
  EXPECT_FALSE(test::wait_until([&] { return vt_->inputs().valid; }, ms_to_ns(400)));
  model([](sim::ValveTerminalModel& m) { m.clear(VtFault::SlowResponses); });
  EXPECT_TRUE(test::wait_until([&] { return vt_->inputs().valid; }, ms_to_ns(2000)));
}

TEST(VtLockstep, HeartbeatChangesEveryPeriodAndInputsGoStaleByTheClock) {
  test::SimRig r;
  r.cycle();
  ASSERT_TRUE(r.in.valid);
  const auto hb_addr = r.cfg.valve_terminal.map.heartbeat;
  std::uint16_t last = r.model.holding_registers[hb_addr];
  hal::Nanos last_change = r.now(), longest = 0;
  for (int k = 0; k < 1000; ++k) {  // 4 s
    r.cycle();
    const auto hb = r.model.holding_registers[hb_addr];
    if (hb != last) {
      longest = std::max(longest, r.now() - last_change);
      last = hb;
      last_change = r.now();
    }
  }
  EXPECT_LE(longest, ms_to_ns(100)) << "interfaces.md: changes at least every 100 ms";
  EXPECT_GE(longest, ms_to_ns(48));
  EXPECT_EQ(r.model.watchdog_trips(), 0U);
  // No exchange for longer than stale_ms: the snapshot is no longer valid.
  r.clock.advance(ms_to_ns(r.cfg.valve_terminal.stale_ms) + 1);
  EXPECT_FALSE(r.vt.inputs().valid);
  // And without exchanges, the model's watchdog fires after 1 s.
  for (int k = 0; k < 300; ++k) {
    r.clock.advance(ms_to_ns(4));
    r.model.step(r.now());
  }
  EXPECT_TRUE(r.model.watchdog_tripped());
}

TEST(VtConfig, RefusesAMapItCannotServe) {
  config::CellConfig cfg;
  hal::ManualClock clock;
  sim::ValveTerminalModel model(cfg.valve_terminal.map);
  sim::VirtualModbusMaster master(model);
  auto bad = cfg.valve_terminal;
  bad.map.cutter_on = bad.map.clamp1_close;
  drivers::ValveTerminal clash(master, bad, cfg.carcass_id, clock);  // constructing never fails
  const auto r1 = clash.configure();
  ASSERT_FALSE(r1.has_value());
  EXPECT_EQ(r1.error().code, drivers::DriverErrorCode::AddressClash);
  EXPECT_EQ(r1.error().message(), "valve_terminal.map: two coils share one address");
  EXPECT_FALSE(clash.start_thread()) << "an unconfigured driver starts no I/O";
  EXPECT_FALSE(clash.exchange_once(0).has_value());
  EXPECT_EQ(master.requests(), 0u) << "nothing went to the terminal";
  auto id = cfg.carcass_id;
  id.source = config::CarcassIdSource::Register;
  id.register_address = cfg.valve_terminal.map.heartbeat;
  drivers::ValveTerminal on_heartbeat(master, cfg.valve_terminal, id, clock);
  const auto r2 = on_heartbeat.configure();
  ASSERT_FALSE(r2.has_value());
  EXPECT_EQ(r2.error().message(), "carcass_id.register_address: is the heartbeat register");
  auto slow = cfg.valve_terminal;
  slow.heartbeat_period_ms = 1000;
  drivers::ValveTerminal too_slow(master, slow, cfg.carcass_id, clock);
  const auto r3 = too_slow.configure();
  ASSERT_FALSE(r3.has_value());
  EXPECT_EQ(r3.error().code, drivers::DriverErrorCode::BadSetting);
  drivers::ValveTerminal good(master, cfg.valve_terminal, cfg.carcass_id, clock);
  EXPECT_TRUE(good.configure().has_value());
  EXPECT_TRUE(good.exchange_once(0).has_value());
}

TEST(VtLockstep, RemappedAddressesAreHonoured) {
  config::CellConfig cfg;
  auto& m = cfg.valve_terminal.map;
  m.clamp1_close = 20;
  m.clamp1_open = 21;
  m.clamp2_close = 10;
  m.clamp2_open = 11;
  m.cutter_on = 40;
  m.clamp1_closed = 100;
  m.clamp1_opened = 101;
  m.clamp2_closed = 102;
  m.clamp2_opened = 103;
  m.carcass_present = 7;
  m.estop_ok = 50;
  m.guard_ok = 51;
  m.cutter_running = 52;
  m.supply_pressure = 30;
  m.clamp1_pressure = 31;
  m.clamp2_pressure = 60;
  m.heartbeat = 9;
  test::SimRig r(cfg);
  r.cycle();
  EXPECT_TRUE(r.in.valid);
  EXPECT_TRUE(r.in.clamp_open[0] && r.in.clamp_open[1] && r.in.estop_ok && r.in.guard_ok && r.in.carcass_present);
  EXPECT_EQ(r.in.supply_kpa, 600);
  r.bank.command_close();
  ASSERT_TRUE(r.run_until([&] { return r.bank.all_closed(); }, ms_to_ns(2000)));
  EXPECT_GE(r.in.clamp_kpa[1], 400);
  EXPECT_NE(r.model.holding_registers[9], 0);
  EXPECT_EQ(r.model.watchdog_trips(), 0U);
}

}  // namespace
}  // namespace ovicut
