#include "hal/linux/tcp_stream.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>

namespace ovicut::hal {
namespace {

int poll_ms(Nanos remaining) {
  if (remaining <= 0) return 0;
  const Nanos ms = (remaining + 999'999) / 1'000'000;
  return static_cast<int>(std::min<Nanos>(ms, 60'000));
}

}  // namespace

TcpStream::~TcpStream() {
  close();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

Expected<void, OsError> TcpStream::open() {
  if (wake_fd_ >= 0) return {};
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) return unexpected(OsError{errno, "eventfd"});
  return {};
}

void TcpStream::wake() const {
  const std::uint64_t one = 1;
  if (wake_fd_ >= 0) (void)!::write(wake_fd_, &one, sizeof one);  // non-blocking: never waits
}

void TcpStream::request_quit() {
  quit_.store(true, std::memory_order_release);
  wake();
}

void TcpStream::drain_wake() const {
  std::uint64_t v;
  (void)!::read(wake_fd_, &v, sizeof v);
}

bool TcpStream::connect(const std::string& host, std::uint16_t port, Nanos deadline) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  char port_text[8];
  std::snprintf(port_text, sizeof port_text, "%u", static_cast<unsigned>(port));
  addrinfo* res = nullptr;
  if (::getaddrinfo(host.c_str(), port_text, &hints, &res) != 0 || res == nullptr) return false;
  for (addrinfo* a = res; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int s = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (s < 0) continue;
    int rc = ::connect(s, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      fd_ = s;  // for wait_fd
      const StreamIo w = wait_fd(POLLOUT, deadline);
      fd_ = -1;
      int err = 0;
      socklen_t l = sizeof err;
      rc = (w == StreamIo::Ok && ::getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &l) == 0 && err == 0) ? 0 : -1;
    }
    if (rc != 0) {
      ::close(s);
      continue;
    }
    const int yes = 1;
    ::setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    fd_ = s;
  }
  ::freeaddrinfo(res);
  return fd_ >= 0;
}

void TcpStream::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool TcpStream::wait_until(Nanos t) {
  while (!quitting()) {
    const Nanos now = clock_.now();
    if (now >= t) return true;
    pollfd p{wake_fd_, POLLIN, 0};
    if (::poll(&p, 1, poll_ms(t - now)) > 0) drain_wake();
  }
  return false;
}

bool TcpStream::wait_idle(Nanos t) {
  const Nanos now = clock_.now();
  pollfd p[2] = {{wake_fd_, POLLIN, 0}, {fd_, POLLIN, 0}};
  const int n = ::poll(p, fd_ >= 0 ? 2 : 1, poll_ms(t - now));
  if (n <= 0) return false;
  if ((p[0].revents & POLLIN) != 0) drain_wake();
  if (fd_ < 0 || p[1].revents == 0) return false;
  char c;
  const ssize_t r = ::recv(fd_, &c, 1, MSG_DONTWAIT | MSG_PEEK);
  return !(r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR));
}

StreamIo TcpStream::wait_fd(short events, Nanos deadline) {
  for (;;) {
    if (quitting()) return StreamIo::Quit;
    const Nanos now = clock_.now();
    if (now >= deadline) return StreamIo::Timeout;
    pollfd p[2] = {{fd_, events, 0}, {wake_fd_, POLLIN, 0}};
    const int n = ::poll(p, 2, poll_ms(deadline - now));
    if (n < 0 && errno != EINTR) return StreamIo::Closed;
    if (n <= 0) continue;
    if ((p[1].revents & POLLIN) != 0) drain_wake();
    if (p[0].revents != 0) return StreamIo::Ok;  // ready, or an error the next call reports
  }
}

StreamIo TcpStream::read_exact(void* buf, std::size_t n, Nanos deadline) {
  auto* p = static_cast<char*>(buf);
  while (n > 0) {
    const ssize_t r = ::recv(fd_, p, n, MSG_DONTWAIT);
    if (r > 0) {
      p += r;
      n -= static_cast<std::size_t>(r);
      continue;
    }
    if (r == 0) return StreamIo::Closed;
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return StreamIo::Closed;
    if (StreamIo w = wait_fd(POLLIN, deadline); w != StreamIo::Ok) return w;
  }
  return StreamIo::Ok;
}

StreamIo TcpStream::write_all(const void* buf, std::size_t n, Nanos deadline) {
  const auto* p = static_cast<const char*>(buf);
  while (n > 0) {
    const ssize_t r = ::send(fd_, p, n, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r > 0) {
      p += r;
      n -= static_cast<std::size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return StreamIo::Closed;
    if (StreamIo w = wait_fd(POLLOUT, deadline); w != StreamIo::Ok) return w;
  }
  return StreamIo::Ok;
}

StreamIo TcpStream::discard(std::size_t n, Nanos deadline) {
  while (n > 0) {
    const std::size_t k = std::min(n, scratch_.size());
    if (StreamIo r = read_exact(scratch_.data(), k, deadline); r != StreamIo::Ok) return r;
    n -= k;
  }
  return StreamIo::Ok;
}

}  // namespace ovicut::hal
