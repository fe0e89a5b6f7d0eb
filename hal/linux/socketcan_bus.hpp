#pragma once
// SocketCanBus: hal::CanBus on a Linux SocketCAN interface (CAN_RAW).
//
// - open() creates a non-blocking CAN_RAW socket bound to the interface, sets
//   the receive filters (CAN_RAW_FILTER) and asks for error frames
//   (CAN_RAW_ERR_FILTER: controller, bus-off, restarted, protocol, ...). It may
//   allocate and fails with an errno-style Error; nothing after it allocates.
// - send(): a write() that fails with ENOBUFS or EAGAIN (the kernel's tx
//   queue is full) puts the frame in a bounded tx ring (capacity from
//   Options), drained in order by later send()/receive()/service() calls when
//   poll() says the socket is writable. Ring full: NoRoom. Order is kept: while
//   the ring holds frames, new frames go behind them.
// - Error frames update state() via the pure decoder (socketcan_error.hpp)
//   and are delivered with error = true.
// - Time stamps: the kernel's SO_TIMESTAMP is wall-clock time, so frames are
//   stamped with the injected monotonic Clock when read. A frame that waited
//   in the socket buffer is stamped late by that wait, never early.
// - Link loss (ENETDOWN, ENODEV, ENXIO on read or write; interface down or
//   removed): link_up() turns false, the tx ring is emptied (stale commands
//   are never sent later), send() answers Error, and the socket is reopened
//   with exponential back-off between reopen_min and reopen_max (measured on
//   the Clock), retried from receive()/service(). Once reopened, a write that
//   succeeds or any frame read brings link_up() back.
// - Not thread-safe; one owner.
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "hal/can_bus.hpp"
#include "hal/os_error.hpp"
#include "hal/clock.hpp"

namespace ovicut::hal {

struct SocketCanOptions {
  std::string interface = "can0";
  std::size_t tx_ring = 64;          // frames buffered on ENOBUFS/EAGAIN
  Nanos reopen_min = ms_to_ns(100);  // back-off after a link loss
  Nanos reopen_max = ms_to_ns(2000);
  bool receive_own = false;  // CAN_RAW_RECV_OWN_MSGS (tests)
};

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus(SocketCanOptions options, const Clock& clock);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Open the socket. Call once at start-up; also usable after close().
  Expected<void, OsError> open();
  void close();

  [[nodiscard]] SendResult send(const CanFrame& frame) override;
  [[nodiscard]] bool receive(CanFrame& out) override;
  [[nodiscard]] BusState state() const override { return state_; }
  [[nodiscard]] CanCounters counters() const override { return counters_; }
  bool set_filters(std::span<const CanFilter> filters) override;
  [[nodiscard]] bool link_up() const override { return fd_ >= 0 && link_up_; }

  // Drain the tx ring and retry a pending reopen; cheap, never blocks.
  void service();
  // Block up to timeout_ms for a frame to read (poll()); for programs and
  // test tools, never for the control cycle. True when readable.
  bool wait_readable(int timeout_ms);
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] std::size_t tx_pending() const { return ring_count_; }
  [[nodiscard]] const OsError& last_error() const { return last_error_; }

 private:
  enum class WriteResult { Ok, Full, Down, Failed };
  WriteResult write_frame(const CanFrame& f);
  void flush_ring();
  void link_lost(int err, const char* what);
  void try_reopen();
  Expected<void, OsError> apply_filters();

  SocketCanOptions opt_;
  const Clock& clock_;
  int fd_ = -1;
  bool link_up_ = false;
  bool opened_once_ = false;
  BusState state_ = BusState::ErrorActive;
  CanCounters counters_;
  OsError last_error_;
  std::vector<CanFrame> ring_;  // sized at construction
  std::size_t ring_head_ = 0, ring_count_ = 0;
  std::array<CanFilter, kMaxCanFilters> filters_{};
  std::size_t n_filters_ = 0;
  Nanos backoff_ = 0;
  Nanos next_reopen_ = 0;
  bool reopen_pending_ = false;
};

}  // namespace ovicut::hal
