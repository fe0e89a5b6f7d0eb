#pragma once
// LoopbackListener: the listening half of the simulators' TCP servers (the
// valve terminal, the scanner bridge): a non-blocking socket bound to
// 127.0.0.1 only - never to every interface - and an eventfd that stop()
// writes to wake the server thread out of its poll().
#include <cstdint>

#include "algo/base/expected.hpp"

namespace ovicut::sim {

class LoopbackListener {
 public:
  LoopbackListener() = default;
  ~LoopbackListener() { close(); }
  LoopbackListener(const LoopbackListener&) = delete;
  LoopbackListener& operator=(const LoopbackListener&) = delete;

  // Binds 127.0.0.1:port (0: the kernel picks one) and listens; returns the
  // port, or errno (e.g. EADDRINUSE) with nothing left open.
  Expected<std::uint16_t, int> open(std::uint16_t port, int backlog);
  void wake() const;  // makes wake_fd() readable
  void close();

  [[nodiscard]] int listen_fd() const { return listen_fd_; }
  [[nodiscard]] int wake_fd() const { return wake_fd_; }
  [[nodiscard]] std::uint16_t port() const { return port_; }

 private:
  int listen_fd_ = -1, wake_fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace ovicut::sim
