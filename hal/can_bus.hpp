#pragma once
// CanBus: a classic CAN 2.0 bus endpoint (8-byte frames, 11- or 29-bit ids),
// as the drivers see it. Implementations: SocketCAN (hal/linux/socketcan_bus),
// the in-process virtual bus and the UDP transport (sim/can/).
//
// Contract, for every implementation:
// - Non-blocking: send() and receive() return at once; neither ever waits on
//   the bus, a socket or a lock held by another thread.
// - send() copies the frame (the caller keeps ownership of its argument) and
//   answers one of:
//     Sent   - the frame was handed to the bus (or to the implementation's own
//              bounded transmit queue, which drains it later, in order);
//     NoRoom - back-pressure: every queue is full; nothing was queued; the
//              caller may retry on a later cycle. A normal result, not an error.
//     Error  - the frame cannot be sent now (link down, bus-off, bad frame:
//              dlc > 8, id out of range); nothing was queued. The implementation
//              keeps trying to recover by itself (reopen with back-off).
//   A stale frame is never sent later behind the caller's back after Error.
// - receive(out) fills `out` with the oldest pending frame and returns true,
//   or returns false at once when none is pending. out.stamp is the arrival
//   time in hal::Nanos on the monotonic clock the implementation was given
//   (never wall-clock time). Frames arrive in bus order per sender.
// - Error frames (out.error == true) are delivered too, after they have
//   updated state(); consumers that do not care skip them. Their id holds the
//   error class bits (the SocketCAN CAN_ERR_* layout), their data the details.
// - Receive filters: a frame passes when (frame.id & mask) == (filter.id & mask)
//   and its extended flag matches, for any one filter; no filter set = all pass.
//   Error frames bypass the filters.
// - No heap allocation after construction/open: queues are sized up front.
// - Not thread-safe: one owner thread (the control cycle) calls it.
#include <array>
#include <cstdint>
#include <span>

#include "hal/clock.hpp"

namespace ovicut::hal {

constexpr std::uint32_t kCanStdIdMask = 0x7FFu;       // 11-bit identifier
constexpr std::uint32_t kCanExtIdMask = 0x1FFFFFFFu;  // 29-bit identifier

struct CanFrame {
  std::uint32_t id = 0;                // 11 or 29 bits (see extended); no flag bits in here
  std::uint8_t dlc = 0;                // 0..8 data bytes
  std::array<std::uint8_t, 8> data{};  // bytes past dlc are zero
  Nanos stamp = 0;                     // receive: monotonic arrival time; ignored by send
  bool extended = false;               // 29-bit identifier
  bool rtr = false;                    // remote transmission request (no data)
  bool error = false;                  // an error frame reported by the controller/driver
};

enum class SendResult { Sent, NoRoom, Error };

// ISO 11898 fault confinement, as the controller reports it. Bus-off: the
// controller has left the bus (transmit error counter > 255); it comes back
// (ErrorActive) after the driver's restart, reported by a "restarted" frame.
enum class BusState { ErrorActive, ErrorPassive, BusOff };

// Monotonic counters since construction; they never decrease or reset.
struct CanCounters {
  std::uint64_t tx_frames = 0;         // frames handed to the bus
  std::uint64_t tx_no_room = 0;        // send() answered NoRoom
  std::uint64_t tx_errors = 0;         // send() answered Error
  std::uint64_t rx_frames = 0;         // frames returned by receive() (data and error)
  std::uint64_t rx_overruns = 0;       // frames lost because a receive queue was full
  std::uint64_t rx_malformed = 0;      // transport-level garbage discarded (UDP, short reads)
  std::uint64_t error_frames = 0;      // error frames seen
  std::uint64_t bus_off_events = 0;    // transitions into BusOff
  std::uint64_t link_down_events = 0;  // link lost (ENETDOWN, ENODEV, ...)
  std::uint64_t reopens = 0;           // successful reopen after a link loss
};

struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

constexpr std::size_t kMaxCanFilters = 16;

// True when `f` passes `filters` by the rule above (error frames always pass).
[[nodiscard]] inline bool can_filter_pass(std::span<const CanFilter> filters, const CanFrame& f) {
  if (f.error || filters.empty()) return true;
  for (const CanFilter& k : filters)
    if (k.extended == f.extended && (f.id & k.mask) == (k.id & k.mask)) return true;
  return false;
}

// A frame send() accepts: dlc <= 8, id within 11/29 bits, rtr carries no data.
[[nodiscard]] inline bool can_frame_valid(const CanFrame& f) {
  if (f.dlc > 8) return false;
  return f.id <= (f.extended ? kCanExtIdMask : kCanStdIdMask);
}

class CanBus {
 public:
  virtual ~CanBus() = default;
  [[nodiscard]] virtual SendResult send(const CanFrame& frame) = 0;
  [[nodiscard]] virtual bool receive(CanFrame& out) = 0;
  [[nodiscard]] virtual BusState state() const = 0;
  [[nodiscard]] virtual CanCounters counters() const = 0;
  // Replace the receive filters (at most kMaxCanFilters; more: false, unchanged).
  // May be called at set-up only (a SocketCAN implementation makes a syscall).
  virtual bool set_filters(std::span<const CanFilter> filters) = 0;
  // False while the transport itself is down (interface down, socket lost).
  [[nodiscard]] virtual bool link_up() const { return true; }
};

}  // namespace ovicut::hal
