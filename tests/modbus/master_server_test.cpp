// The libmodbus master against the valve-terminal simulator, a real libmodbus
// TCP server on 127.0.0.1: every table, exceptions, timeouts, connection drop
// and reconnect, back-off, server restart.
#include <gtest/gtest.h>

#include <array>
#include <memory>

#include "config/cell_config.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"
#include "tcp_rig.hpp"

namespace ovicut {
namespace {

using hal::ModbusConnectionState;
using hal::ModbusErrorKind;
using hal::ms_to_ns;

sim::VtModelParams no_watchdog() {
  sim::VtModelParams p;
  p.watchdog = ms_to_ns(3'600'000);  // these tests write coils without a heartbeat
  return p;
}

class MasterServer : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ =
        std::make_unique<sim::ValveTerminalServer>(cfg_.valve_terminal.map, sim::VtServerOptions{}, no_watchdog());
    auto port = server_->start();
    ASSERT_TRUE(port.has_value()) << "server start: errno " << port.error();
    opt_.port = *port;
    opt_.response_timeout = ms_to_ns(50);
    opt_.reconnect_min = ms_to_ns(20);
    opt_.reconnect_max = ms_to_ns(200);
    master_ = std::make_unique<hal::LibmodbusMaster>(opt_, clock_);
  }
  config::CellConfig cfg_;
  hal::SystemClock clock_;
  hal::LibmodbusOptions opt_;
  std::unique_ptr<sim::ValveTerminalServer> server_;
  std::unique_ptr<hal::LibmodbusMaster> master_;
};

TEST_F(MasterServer, ReadsEveryTableWithTheDocumentedInitialState) {
  EXPECT_EQ(master_->state(), ModbusConnectionState::Disconnected);
  std::array<std::uint8_t, 5> coils{9, 9, 9, 9, 9};
  ASSERT_TRUE(master_->read_coils(0, coils));
  EXPECT_EQ(master_->state(), ModbusConnectionState::Connected);
  EXPECT_EQ(coils, (std::array<std::uint8_t, 5>{0, 0, 0, 0, 0}));

  std::array<std::uint8_t, 8> di{};
  ASSERT_TRUE(master_->read_discrete_inputs(0, di));
  // closed1, open1, closed2, open2, carcass, estop ok, guard ok, cutter running
  EXPECT_EQ(di, (std::array<std::uint8_t, 8>{0, 1, 0, 1, 1, 1, 1, 0}));

  std::array<std::uint16_t, 3> ir{};
  ASSERT_TRUE(master_->read_input_registers(0, ir));
  EXPECT_EQ(ir, (std::array<std::uint16_t, 3>{600, 0, 0}));

  std::array<std::uint16_t, 2> hr{7, 7};
  ASSERT_TRUE(master_->read_holding_registers(0, hr));
  EXPECT_EQ(hr, (std::array<std::uint16_t, 2>{0, 0}));
}

TEST_F(MasterServer, WritesCoilsAndRegistersThatReadBack) {
  const std::array<std::uint8_t, 5> on{1, 0, 0, 1, 1};
  ASSERT_TRUE(master_->write_coils(0, on));
  std::array<std::uint8_t, 5> back{};
  ASSERT_TRUE(master_->read_coils(0, back));
  EXPECT_EQ(back, on);
  EXPECT_TRUE(server_->with_model(
      [](sim::ValveTerminalModel& m) { return m.coil(0) && m.coil(3) && m.coil(4) && !m.coil(1); }));

  ASSERT_TRUE(master_->write_register(0, 4321));
  const std::array<std::uint16_t, 3> regs{11, 22, 33};
  ASSERT_TRUE(master_->write_registers(10, regs));
  std::array<std::uint16_t, 1> hb{};
  ASSERT_TRUE(master_->read_holding_registers(0, hb));
  EXPECT_EQ(hb[0], 4321);
  std::array<std::uint16_t, 3> r{};
  ASSERT_TRUE(master_->read_holding_registers(10, r));
  EXPECT_EQ(r, regs);
}

TEST_F(MasterServer, ExceptionKeepsTheLinkAndInvalidSizesSendNothing) {
  std::array<std::uint8_t, 10> bits{};
  auto s = master_->read_coils(250, bits);  // 250..259: beyond the 256-bit table
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().kind, ModbusErrorKind::Exception);
  EXPECT_EQ(s.error().exception, hal::ModbusExceptionCode::IllegalDataAddress);
  EXPECT_EQ(master_->state(), ModbusConnectionState::Connected);
  std::array<std::uint16_t, 1> one{};
  EXPECT_TRUE(master_->read_input_registers(0, one));  // still serving on the same link

  const auto before = server_->requests();
  auto e = master_->read_holding_registers(0, std::span<std::uint16_t>{});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().kind, ModbusErrorKind::InvalidArgument);
  std::array<std::uint16_t, 126> too_many{};
  EXPECT_EQ(master_->read_input_registers(0, too_many).error().kind, ModbusErrorKind::InvalidArgument);
  EXPECT_EQ(server_->requests(), before);
}

TEST_F(MasterServer, SlowResponsesTimeOutWithinTheResponseTimeoutThenRecover) {
  std::array<std::uint16_t, 3> ir{};
  ASSERT_TRUE(master_->read_input_registers(0, ir));
  server_->with_model([](sim::ValveTerminalModel& m) { m.inject(sim::VtFault::SlowResponses); });
  const hal::Nanos t0 = clock_.now();
  auto s = master_->read_input_registers(0, ir);
  const hal::Nanos took = clock_.now() - t0;
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().kind, ModbusErrorKind::Timeout);
  EXPECT_GE(took, ms_to_ns(45));
  EXPECT_LT(took, ms_to_ns(180)) << "a request must not block much past its timeout";
  EXPECT_EQ(master_->state(), ModbusConnectionState::Backoff);

  server_->with_model([](sim::ValveTerminalModel& m) { m.clear(sim::VtFault::SlowResponses); });
  EXPECT_TRUE(test::wait_until([&] { return master_->read_input_registers(0, ir).has_value(); }, ms_to_ns(2000)));
  EXPECT_EQ(ir[0], 600);
  EXPECT_EQ(master_->state(), ModbusConnectionState::Connected);
}

TEST_F(MasterServer, ConnectionDropIsDetectedAndReconnectedAfterBackoff) {
  std::array<std::uint8_t, 8> di{};
  ASSERT_TRUE(master_->read_discrete_inputs(0, di));
  server_->with_model([](sim::ValveTerminalModel& m) { m.inject(sim::VtFault::ConnectionDrop); });
  ASSERT_TRUE(test::wait_until([&] { return server_->clients() == 0; }, ms_to_ns(1000)));
  auto s = master_->read_discrete_inputs(0, di);
  ASSERT_FALSE(s);
  EXPECT_TRUE(s.error().kind == ModbusErrorKind::Disconnected || s.error().kind == ModbusErrorKind::Io)
      << hal::to_string(s.error().kind);
  EXPECT_EQ(master_->state(), ModbusConnectionState::Backoff);
  // During the back-off a request fails at once, without I/O.
  const auto attempts = master_->connect_attempts();
  const hal::Nanos t0 = clock_.now();
  auto quick = master_->read_discrete_inputs(0, di);
  EXPECT_LT(clock_.now() - t0, ms_to_ns(5));
  ASSERT_FALSE(quick);
  EXPECT_EQ(quick.error().kind, ModbusErrorKind::Disconnected);
  EXPECT_EQ(master_->connect_attempts(), attempts);

  // While the drop lasts, attempts go on at back-off pace, each one refused.
  EXPECT_FALSE(test::wait_until([&] { return master_->read_discrete_inputs(0, di).has_value(); }, ms_to_ns(300)));
  EXPECT_GT(master_->connect_attempts(), attempts);

  server_->with_model([](sim::ValveTerminalModel& m) { m.clear(sim::VtFault::ConnectionDrop); });
  const hal::Nanos t1 = clock_.now();
  ASSERT_TRUE(test::wait_until([&] { return master_->read_discrete_inputs(0, di).has_value(); }, ms_to_ns(2000)));
  EXPECT_LT(clock_.now() - t1, opt_.reconnect_max + ms_to_ns(150)) << "reconnect within the back-off maximum";
  EXPECT_EQ(di[1], 1);
  EXPECT_EQ(master_->state(), ModbusConnectionState::Connected);
}

TEST_F(MasterServer, ServerRestartOnTheSamePortIsRejoined) {
  std::array<std::uint16_t, 3> ir{};
  ASSERT_TRUE(master_->read_input_registers(0, ir));
  const std::uint16_t port = server_->port();
  server_->stop();
  server_.reset();
  auto s = master_->read_input_registers(0, ir);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().kind, ModbusErrorKind::Disconnected);

  sim::VtServerOptions o;
  o.port = port;
  server_ = std::make_unique<sim::ValveTerminalServer>(cfg_.valve_terminal.map, o, no_watchdog());
  ASSERT_TRUE(server_->start().has_value());
  ir = {};
  ASSERT_TRUE(test::wait_until([&] { return master_->read_input_registers(0, ir).has_value(); }, ms_to_ns(2000)));
  EXPECT_EQ(ir[0], 600);
  EXPECT_GE(master_->connects(), 2U);
}

// Back-off timing by a hand-driven clock: nothing listens, every attempt is
// refused at once; the delay doubles from reconnect_min up to reconnect_max.
TEST(MasterBackoff, DoublesFromMinimumToMaximumAndResetsOnSuccess) {
  config::CellConfig cfg;
  hal::ManualClock clock(ms_to_ns(1000));
  // A port nobody listens on: bind one, note it, close it.
  std::uint16_t port = 0;
  {
    sim::ValveTerminalServer probe(cfg.valve_terminal.map);
    auto p = probe.start();
    ASSERT_TRUE(p.has_value());
    port = *p;
  }
  hal::LibmodbusOptions o;
  o.port = port;
  o.reconnect_min = ms_to_ns(100);
  o.reconnect_max = ms_to_ns(2000);
  hal::LibmodbusMaster m(o, clock);
  std::array<std::uint16_t, 1> r{};
  const hal::Nanos expected[] = {100, 200, 400, 800, 1600, 2000, 2000};
  for (hal::Nanos d : expected) {
    const auto attempts = m.connect_attempts();
    auto s = m.read_input_registers(0, r);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().kind, ModbusErrorKind::Disconnected);
    EXPECT_EQ(m.connect_attempts(), attempts + 1);
    EXPECT_EQ(m.state(), ModbusConnectionState::Backoff);
    EXPECT_EQ(m.next_attempt() - clock.now(), ms_to_ns(d));
    clock.advance(ms_to_ns(d) - 1);
    EXPECT_FALSE(m.read_input_registers(0, r));
    EXPECT_EQ(m.connect_attempts(), attempts + 1) << "no attempt before the back-off has run out";
    clock.advance(1);
  }
  // Now a server appears on that port: the next attempt connects and the delay resets.
  sim::VtServerOptions so;
  so.port = port;
  sim::ValveTerminalServer server(cfg.valve_terminal.map, so);
  ASSERT_TRUE(server.start().has_value());
  ASSERT_TRUE(m.read_input_registers(0, r));
  EXPECT_EQ(r[0], 600);
  EXPECT_EQ(m.backoff_delay(), ms_to_ns(100));
}

}  // namespace
}  // namespace ovicut
