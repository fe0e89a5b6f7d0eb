#pragma once
// TcpStream: a TCP client connection for one I/O thread, every wait bounded
// by a deadline on the injected clock and interruptible from any thread
// (wake(), request_quit()). The transport only: no protocol, no job state.
// The scanner link's driver (drivers/scanner_link) runs its protocol on it.
//
// open() makes the wake eventfd (start-up). connect() resolves the host
// (getaddrinfo) and connects non-blocking within the deadline; TCP_NODELAY.
// read_exact / write_all / discard move exactly n bytes or report Timeout,
// Closed (peer closed, reset, error) or Quit.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "algo/base/expected.hpp"
#include "hal/clock.hpp"
#include "hal/os_error.hpp"

namespace ovicut::hal {

enum class StreamIo : std::uint8_t { Ok, Timeout, Closed, Quit };

class TcpStream {
 public:
  explicit TcpStream(const Clock& clock) : clock_(clock) {}
  ~TcpStream();
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;

  // Start-up: the wake eventfd.
  Expected<void, OsError> open();

  // Any thread, never blocks: interrupt the current or next wait once.
  void wake() const;
  // Any thread: every wait from now on returns Quit.
  void request_quit();
  [[nodiscard]] bool quitting() const { return quit_.load(std::memory_order_acquire); }

  // I/O thread only.
  bool connect(const std::string& host, std::uint16_t port, Nanos deadline);
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  StreamIo read_exact(void* buf, std::size_t n, Nanos deadline);
  StreamIo write_all(const void* buf, std::size_t n, Nanos deadline);
  StreamIo discard(std::size_t n, Nanos deadline);
  // Sleeps until t, a wake() or quit; false on quit.
  bool wait_until(Nanos t);
  // Idle: waits until t for a wake() or for bytes (or a close) from the peer.
  // True when the peer sent something or closed while nothing was asked of it.
  bool wait_idle(Nanos t);

 private:
  StreamIo wait_fd(short events, Nanos deadline);
  void drain_wake() const;

  const Clock& clock_;
  int wake_fd_ = -1;
  int fd_ = -1;
  std::atomic<bool> quit_{false};
  std::array<char, 4096> scratch_{};  // discarded payload
};

}  // namespace ovicut::hal
