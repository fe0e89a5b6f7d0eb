#include "hal/linux/socketcan_error.hpp"

#include <linux/can/error.h>

namespace ovicut::hal {

CanErrorInfo decode_can_error(std::uint32_t id, const std::array<std::uint8_t, 8>& d) {
  CanErrorInfo e;
  e.bus_off = (id & CAN_ERR_BUSOFF) != 0;
  e.restarted = (id & CAN_ERR_RESTARTED) != 0;
  e.tx_timeout = (id & CAN_ERR_TX_TIMEOUT) != 0;
  e.lost_arbitration = (id & CAN_ERR_LOSTARB) != 0;
  e.protocol_violation = (id & CAN_ERR_PROT) != 0;
  e.no_ack = (id & CAN_ERR_ACK) != 0;
  e.bus_error = (id & CAN_ERR_BUSERROR) != 0;
  e.transceiver = (id & CAN_ERR_TRX) != 0;
  if (id & CAN_ERR_CRTL) {
    const std::uint8_t c = d[1];
    e.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    e.error_warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    e.rx_overflow = (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0;
    e.back_to_active = (c & CAN_ERR_CRTL_ACTIVE) != 0;
  }
#ifdef CAN_ERR_CNT
  if (id & CAN_ERR_CNT) {
    e.has_counters = true;
    e.tx_errors = d[6];
    e.rx_errors = d[7];
  }
#endif
  return e;
}

BusState next_bus_state(BusState current, const CanErrorInfo& e) {
  if (e.bus_off) return BusState::BusOff;
  if (e.restarted || e.back_to_active) return BusState::ErrorActive;
  // A bus-off controller stays off until it reports the restart (or its
  // return to error-active): passive reports and counters do not end it.
  if (current == BusState::BusOff) return current;
  if (e.error_passive) return BusState::ErrorPassive;
  if (e.has_counters) {
    return (e.tx_errors >= 128 || e.rx_errors >= 128) ? BusState::ErrorPassive : BusState::ErrorActive;
  }
  return current;
}

}  // namespace ovicut::hal
