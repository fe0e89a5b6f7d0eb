#include "app/control/control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace ovicut::app {
namespace {
constexpr std::size_t kMaxAnswer = 16 * 1024;

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};
}  // namespace

ControlSendResult send_control_command(const std::string& socket_path, const std::string& line, std::string& reply,
                                       int timeout_ms) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  auto left_ms = [&] {
    const auto d = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    return d > 0 ? static_cast<int>(d) : 0;
  };
  reply.clear();
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (socket_path.empty() || socket_path.size() >= sizeof a.sun_path) {
    reply = socket_path + ": not a usable socket path";
    return ControlSendResult::IoError;
  }
  std::memcpy(a.sun_path, socket_path.data(), socket_path.size());
  Fd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (fd.get() < 0) {
    reply = std::string("socket: ") + std::strerror(errno);
    return ControlSendResult::IoError;
  }
  for (;;) {
    if (::connect(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) break;
    const int err = errno;
    if (err == ENOENT || err == ECONNREFUSED || err == ENOTSOCK) {
      reply = socket_path + ": " + std::strerror(err);
      return ControlSendResult::NoController;
    }
    if (err == EAGAIN || err == EINTR) {  // listen backlog full: retry until the deadline
      if (left_ms() == 0) return ControlSendResult::Timeout;
      ::poll(nullptr, 0, 5);
      continue;
    }
    reply = socket_path + ": " + std::strerror(err);
    return ControlSendResult::IoError;
  }
  const std::string out = line + "\n";
  std::size_t sent = 0;
  while (sent < out.size()) {
    const ssize_t n = ::send(fd.get(), out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd.get(), POLLOUT, 0};
      if (::poll(&p, 1, left_ms()) <= 0) return ControlSendResult::Timeout;
      continue;
    }
    // The server may have answered ("busy") and closed before reading: read it.
    if (n < 0 && (errno == EPIPE || errno == ECONNRESET)) break;
    reply = std::string("send: ") + std::strerror(errno);
    return ControlSendResult::IoError;
  }
  std::string got;
  char buf[1024];
  for (;;) {
    pollfd p{fd.get(), POLLIN, 0};
    const int rc = ::poll(&p, 1, left_ms());
    if (rc == 0) return ControlSendResult::Timeout;
    if (rc < 0) {
      if (errno == EINTR) continue;
      reply = std::string("poll: ") + std::strerror(errno);
      return ControlSendResult::IoError;
    }
    const ssize_t n = ::recv(fd.get(), buf, sizeof buf, 0);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      if (errno == ECONNRESET) break;  // whatever arrived before the reset stands
      reply = std::string("recv: ") + std::strerror(errno);
      return ControlSendResult::IoError;
    }
    if (n == 0) break;
    got.append(buf, static_cast<std::size_t>(n));
    if (got.find('\n') != std::string::npos || got.size() > kMaxAnswer) break;
  }
  const std::size_t nl = got.find('\n');
  if (nl == std::string::npos) {
    reply = "the controller closed the connection without an answer";
    return ControlSendResult::IoError;
  }
  reply = got.substr(0, nl);
  return ControlSendResult::Ok;
}

}  // namespace ovicut::app
