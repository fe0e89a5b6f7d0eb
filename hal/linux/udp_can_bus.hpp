#pragma once
// UdpCanBus: hal::CanBus carrying CAN frames in UDP datagrams between two
// processes on the loopback interface, so a simulated robot can run in its own
// process. Point to point: one local socket, one peer. Only 127.0.0.0/8
// addresses are accepted (the cell's network tests stay on loopback).
//
// Datagram (24 bytes, little-endian; docs/robot-link.md "UDP transport"):
//   0..3   magic 'O' 'V' 'C' '1'
//   4..7   sender's datagram counter (+1 per datagram; gaps = lost datagrams)
//   8..11  CAN id (11 or 29 bits, no flag bits)
//   12     dlc 0..8
//   13     flags: bit0 extended, bit1 rtr, bit2 error frame; others zero
//   14..15 zero
//   16..23 data (bytes past dlc zero)
// Anything else (length, magic, flags, dlc, id range, reserved bytes, another
// sender) is discarded and counted in rx_malformed.
//
// A remote port 0 means "the first peer that sends to us": the side that
// binds first (port 0 = ephemeral, see local_port()) hands its port to the
// other; until the peer is known, send() answers Error. send() maps
// EAGAIN/ENOBUFS to NoRoom. Receive stamps come from the injected monotonic
// Clock at read time. Non-blocking throughout; nothing allocates after open().
#include <string_view>

#include "algo/base/expected.hpp"
#include "hal/can_bus.hpp"
#include "hal/os_error.hpp"
#include "hal/clock.hpp"

namespace ovicut::hal {

constexpr std::size_t kUdpCanDatagramSize = 24;

// Datagram codec (pure; used by the bus and the fuzz tests).
void encode_udp_can(const hal::CanFrame& f, std::uint32_t counter, std::uint8_t* out24);
// False (out untouched) unless the datagram is exactly valid.
[[nodiscard]] bool decode_udp_can(const std::uint8_t* data, std::size_t n, hal::CanFrame& out, std::uint32_t& counter);

class UdpCanBus final : public hal::CanBus {
 public:
  explicit UdpCanBus(const hal::Clock& clock) : clock_(clock) {}
  ~UdpCanBus() override;
  UdpCanBus(const UdpCanBus&) = delete;
  UdpCanBus& operator=(const UdpCanBus&) = delete;

  // local, remote: "HOST:PORT" with HOST in 127.0.0.0/8.
  Expected<void, OsError> open(std::string_view local, std::string_view remote);
  void close();
  [[nodiscard]] std::uint16_t local_port() const { return local_port_; }
  [[nodiscard]] bool peer_known() const { return peer_known_; }
  [[nodiscard]] std::uint64_t datagrams_lost() const { return lost_; }

  [[nodiscard]] hal::SendResult send(const hal::CanFrame& frame) override;
  [[nodiscard]] bool receive(hal::CanFrame& out) override;
  [[nodiscard]] hal::BusState state() const override { return hal::BusState::ErrorActive; }
  [[nodiscard]] hal::CanCounters counters() const override { return counters_; }
  bool set_filters(std::span<const hal::CanFilter> filters) override;
  [[nodiscard]] bool link_up() const override { return fd_ >= 0; }
  bool wait_readable(int timeout_ms);  // for programs, never the control cycle

 private:
  const hal::Clock& clock_;
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::uint32_t peer_addr_ = 0;  // network order
  std::uint16_t peer_port_ = 0;  // network order
  bool peer_known_ = false;
  std::uint32_t tx_counter_ = 0, rx_counter_ = 0;
  bool rx_counter_valid_ = false;
  std::uint64_t lost_ = 0;
  hal::CanCounters counters_;
  std::array<hal::CanFilter, hal::kMaxCanFilters> filters_{};
  std::size_t n_filters_ = 0;
};

}  // namespace ovicut::hal
