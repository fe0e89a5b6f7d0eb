// The SocketCAN error-frame decoder, without a kernel.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include "hal/linux/socketcan_error.hpp"

namespace ovicut::hal {
namespace {

std::array<std::uint8_t, 8> data(std::uint8_t ctrl = 0, std::uint8_t tx = 0, std::uint8_t rx = 0) {
  return {0, ctrl, 0, 0, 0, 0, tx, rx};
}

TEST(SocketCanErrorDecoder, BusOffAndRestart) {
  const CanErrorInfo off = decode_can_error(CAN_ERR_BUSOFF, data());
  EXPECT_TRUE(off.bus_off);
  EXPECT_EQ(next_bus_state(BusState::ErrorActive, off), BusState::BusOff);
  // Passive reports while off do not bring it back; only the restart does.
  const CanErrorInfo passive = decode_can_error(CAN_ERR_CRTL, data(CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(next_bus_state(BusState::BusOff, passive), BusState::BusOff);
  const CanErrorInfo cnt = decode_can_error(CAN_ERR_CNT, data(0, 10, 0));
  EXPECT_EQ(next_bus_state(BusState::BusOff, cnt), BusState::BusOff);
  const CanErrorInfo restarted = decode_can_error(CAN_ERR_RESTARTED, data());
  EXPECT_TRUE(restarted.restarted);
  EXPECT_EQ(next_bus_state(BusState::BusOff, restarted), BusState::ErrorActive);
}

TEST(SocketCanErrorDecoder, PassiveWarningActive) {
  EXPECT_EQ(next_bus_state(BusState::ErrorActive, decode_can_error(CAN_ERR_CRTL, data(CAN_ERR_CRTL_RX_PASSIVE))),
            BusState::ErrorPassive);
  const CanErrorInfo warn = decode_can_error(CAN_ERR_CRTL, data(CAN_ERR_CRTL_TX_WARNING));
  EXPECT_TRUE(warn.error_warning);
  EXPECT_EQ(next_bus_state(BusState::ErrorActive, warn), BusState::ErrorActive);
  EXPECT_EQ(next_bus_state(BusState::ErrorPassive, warn), BusState::ErrorPassive);  // warning alone: no change
  EXPECT_EQ(next_bus_state(BusState::ErrorPassive, decode_can_error(CAN_ERR_CRTL, data(CAN_ERR_CRTL_ACTIVE))),
            BusState::ErrorActive);
  const CanErrorInfo ovf = decode_can_error(CAN_ERR_CRTL, data(CAN_ERR_CRTL_RX_OVERFLOW));
  EXPECT_TRUE(ovf.rx_overflow);
  EXPECT_EQ(next_bus_state(BusState::ErrorActive, ovf), BusState::ErrorActive);
}

TEST(SocketCanErrorDecoder, Counters) {
  EXPECT_EQ(next_bus_state(BusState::ErrorActive, decode_can_error(CAN_ERR_CNT, data(0, 128, 0))),
            BusState::ErrorPassive);
  EXPECT_EQ(next_bus_state(BusState::ErrorActive, decode_can_error(CAN_ERR_CNT, data(0, 0, 200))),
            BusState::ErrorPassive);
  EXPECT_EQ(next_bus_state(BusState::ErrorPassive, decode_can_error(CAN_ERR_CNT, data(0, 127, 127))),
            BusState::ErrorActive);
  const CanErrorInfo e = decode_can_error(CAN_ERR_CNT | CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_LOSTARB, data(0, 5, 6));
  EXPECT_TRUE(e.has_counters);
  EXPECT_EQ(e.tx_errors, 5);
  EXPECT_EQ(e.rx_errors, 6);
  EXPECT_TRUE(e.protocol_violation);
  EXPECT_TRUE(e.no_ack);
  EXPECT_TRUE(e.lost_arbitration);
}

TEST(SocketCanErrorDecoder, OtherClassesLeaveTheStateAlone) {
  for (std::uint32_t id :
       {CAN_ERR_TX_TIMEOUT, CAN_ERR_LOSTARB, CAN_ERR_PROT, CAN_ERR_TRX, CAN_ERR_ACK, CAN_ERR_BUSERROR}) {
    for (BusState s : {BusState::ErrorActive, BusState::ErrorPassive, BusState::BusOff})
      EXPECT_EQ(next_bus_state(s, decode_can_error(id, data())), s) << std::hex << id;
  }
}

}  // namespace
}  // namespace ovicut::hal
