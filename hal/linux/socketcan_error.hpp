#pragma once
// Decoding of SocketCAN error frames (linux/can/error.h) into bus state.
// Pure functions: no socket, no kernel, testable anywhere.
//
// An error frame's id carries class bits (CAN_ERR_BUSOFF, CAN_ERR_CRTL, ...),
// its data the details: data[1] the controller status (warning / passive /
// back to active), data[6] and data[7] the tx and rx error counters when
// CAN_ERR_CNT is set. The state is derived in this order of precedence:
// bus-off; restarted or back-to-active (-> active); a bus-off controller
// otherwise stays bus-off; passive reported (-> passive); counters (ISO 11898:
// either >= 128 -> passive, else active); anything else leaves it unchanged
// (warnings, protocol errors, lost arbitration, ...).
#include <cstdint>

#include "hal/can_bus.hpp"

namespace ovicut::hal {

struct CanErrorInfo {
  bool bus_off = false;
  bool restarted = false;       // controller restarted after bus-off
  bool error_passive = false;   // rx or tx passive reported
  bool error_warning = false;   // rx or tx warning level reported
  bool back_to_active = false;  // CAN_ERR_CRTL_ACTIVE
  bool rx_overflow = false;     // controller rx buffer overflow
  bool tx_timeout = false;
  bool lost_arbitration = false;
  bool protocol_violation = false;
  bool no_ack = false;
  bool bus_error = false;
  bool transceiver = false;
  bool has_counters = false;
  std::uint8_t tx_errors = 0, rx_errors = 0;
};

// Decode the class bits (`id` without CAN_ERR_FLAG) and data of an error frame.
[[nodiscard]] CanErrorInfo decode_can_error(std::uint32_t id, const std::array<std::uint8_t, 8>& data);

// The bus state after `info`, starting from `current`.
[[nodiscard]] BusState next_bus_state(BusState current, const CanErrorInfo& info);

}  // namespace ovicut::hal
