#include "hal/linux/tcp_scanner.hpp"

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
#include <cstring>
#include <stdexcept>

#include "hal/linux/scanner_wire.hpp"

namespace ovicut::hal {
namespace {

namespace wire = scanner_wire;
static_assert(sizeof(cloud::Point) == wire::kPointBytes, "a cloud point is 3 packed float32");
constexpr Nanos kConnectTimeout = ms_to_ns(1000);
constexpr Nanos kIdleWait = ms_to_ns(100);

int poll_ms(Nanos remaining) {
  if (remaining <= 0) return 0;
  const Nanos ms = (remaining + 999'999) / 1'000'000;
  return static_cast<int>(std::min<Nanos>(ms, 60'000));
}

}  // namespace

const char* to_string(ScanError e) {
  switch (e) {
    case ScanError::None:
      return "none";
    case ScanError::Timeout:
      return "timeout";
    case ScanError::Disconnected:
      return "disconnected";
    case ScanError::Protocol:
      return "protocol error";
    case ScanError::Capacity:
      return "more points than the buffer holds";
    case ScanError::Bridge:
      return "error reply";
    case ScanError::BadPose:
      return "target pose not rigid";
  }
  return "?";
}

TcpScanner::TcpScanner(const TcpScannerOptions& options) : opt_(options), delay_(options.reconnect_min) {
  if (opt_.timeout <= 0 || opt_.reconnect_min <= 0 || opt_.reconnect_max < opt_.reconnect_min)
    throw std::invalid_argument("scanner link: bad timing options");
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error(std::string("scanner link: eventfd: ") + std::strerror(errno));
  thread_ = std::thread([this] { run(); });
}

TcpScanner::~TcpScanner() {
  quit_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
  ::close(wake_fd_);
}

bool TcpScanner::start_job(Job job, cloud::PointCloud* out) {
  if (state_.load(std::memory_order_acquire) != ScanState::Idle) return false;
  if (out != nullptr) out->clear();  // keeps the capacity
  out_ = out;
  kind_ = job;
  ++seq_;
  error_.store(ScanError::None, std::memory_order_relaxed);
  state_.store(ScanState::Busy, std::memory_order_release);
  job_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);  // eventfd, non-blocking: never waits
  return true;
}

bool TcpScanner::trigger(cloud::PointCloud& out) { return start_job(Job::Scan, &out); }
bool TcpScanner::trigger_target() { return start_job(Job::Target, nullptr); }

void TcpScanner::acknowledge() {
  const ScanState s = state_.load(std::memory_order_acquire);
  if (s == ScanState::Ready || s == ScanState::Failed) state_.store(ScanState::Idle, std::memory_order_release);
}

void TcpScanner::drain_wake() const {
  std::uint64_t v;
  (void)!::read(wake_fd_, &v, sizeof v);
}

// ---- I/O thread -----------------------------------------------------------------

void TcpScanner::run() {
  while (!quit_.load(std::memory_order_acquire)) {
    Nanos now = clock_.now();
    if (fd_ < 0 && now >= next_attempt_) {
      try_connect(now + std::min(kConnectTimeout, opt_.timeout));
      now = clock_.now();
    }
    if (job_.exchange(false, std::memory_order_acq_rel)) {
      do_job(now + opt_.timeout);
      continue;
    }
    // Idle: wait for a job, the next connection attempt, or the bridge.
    Nanos until = now + kIdleWait;
    if (fd_ < 0) until = std::min(until, std::max(next_attempt_, now));
    pollfd p[2] = {{wake_fd_, POLLIN, 0}, {fd_, POLLIN, 0}};
    const int n = ::poll(p, fd_ >= 0 ? 2 : 1, poll_ms(until - now));
    if (n <= 0) continue;
    if ((p[0].revents & POLLIN) != 0) drain_wake();
    if (fd_ >= 0 && p[1].revents != 0) {
      // Nothing is due from the bridge while no request is out: it closed, or
      // it sent unsolicited bytes. Either way the stream is not to be trusted.
      char c;
      const ssize_t r = ::recv(fd_, &c, 1, MSG_DONTWAIT | MSG_PEEK);
      if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      reset_connection();
    }
  }
}

bool TcpScanner::wait_until(Nanos t) {
  while (!quit_.load(std::memory_order_acquire)) {
    const Nanos now = clock_.now();
    if (now >= t) return true;
    pollfd p{wake_fd_, POLLIN, 0};
    if (::poll(&p, 1, poll_ms(t - now)) > 0) drain_wake();
  }
  return false;
}

void TcpScanner::finish(ScanError e) {
  error_.store(e, std::memory_order_release);
  state_.store(e == ScanError::None ? ScanState::Ready : ScanState::Failed, std::memory_order_release);
}

void TcpScanner::do_job(Nanos deadline) {
  // The link first: the bridge may be coming back.
  while (fd_ < 0) {
    const Nanos now = clock_.now();
    if (now >= deadline) return finish(ScanError::Disconnected);
    if (now >= next_attempt_) {
      try_connect(std::min(deadline, now + kConnectTimeout));
    } else if (!wait_until(std::min(next_attempt_, deadline))) {
      return finish(ScanError::Disconnected);
    }
  }
  const bool scan = kind_ == Job::Scan;
  std::array<char, 32> line{};
  const int len = std::snprintf(line.data(), line.size(), "%s %u\n", scan ? "SCAN" : "TARGET", seq_);
  const auto io_fail = [this](Io r) {
    reset_connection();
    finish(r == Io::Timeout ? ScanError::Timeout : ScanError::Disconnected);
  };
  const auto protocol_fail = [this] {
    reset_connection();
    finish(ScanError::Protocol);
  };
  if (Io r = write_all(line.data(), static_cast<std::size_t>(len), deadline); r != Io::Ok) return io_fail(r);

  std::array<unsigned char, wire::kHeaderBytes> h{};
  if (Io r = read_exact(h.data(), h.size(), deadline); r != Io::Ok) return io_fail(r);
  const wire::ReplyHeader hdr = wire::decode_header(h.data());
  const std::size_t bytes = hdr.length;
  switch (wire::judge(hdr, seq_, scan)) {
    case wire::Verdict::Protocol:
      return protocol_fail();
    case wire::Verdict::Error: {
      const std::size_t keep = std::min(bytes, kMaxErrorText);
      error_text_.fill('\0');
      if (Io r = read_exact(error_text_.data(), keep, deadline); r != Io::Ok) return io_fail(r);
      if (Io r = discard(bytes - keep, deadline); r != Io::Ok) return io_fail(r);
      return finish(ScanError::Bridge);
    }
    case wire::Verdict::Cloud: {
      const std::size_t n = bytes / wire::kPointBytes;
      const std::size_t take = std::min(n, out_->capacity());
      (void)out_->resize(take);  // within the capacity: no allocation
      if (Io r = read_exact(out_->data(), take * wire::kPointBytes, deadline); r != Io::Ok) {
        out_->clear();
        return io_fail(r);
      }
      if (Io r = discard((n - take) * wire::kPointBytes, deadline); r != Io::Ok) return io_fail(r);
      delay_ = opt_.reconnect_min;
      return finish(n > take ? ScanError::Capacity : ScanError::None);
    }
    case wire::Verdict::Target:
      break;
  }
  std::array<unsigned char, wire::kTargetBytes> m{};
  if (Io r = read_exact(m.data(), m.size(), deadline); r != Io::Ok) return io_fail(r);
  delay_ = opt_.reconnect_min;
  const std::optional<Pose> P = wire::decode_target(m.data());
  if (!P) return finish(ScanError::BadPose);
  target_ = *P;
  finish(ScanError::None);
}

void TcpScanner::try_connect(Nanos deadline) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  char port[8];
  std::snprintf(port, sizeof port, "%u", static_cast<unsigned>(opt_.port));
  addrinfo* res = nullptr;
  if (::getaddrinfo(opt_.host.c_str(), port, &hints, &res) != 0 || res == nullptr) return enter_backoff();
  for (addrinfo* a = res; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int s = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (s < 0) continue;
    int rc = ::connect(s, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      fd_ = s;  // for wait_fd
      const Io w = wait_fd(POLLOUT, deadline);
      fd_ = -1;
      int err = 0;
      socklen_t l = sizeof err;
      rc = (w == Io::Ok && ::getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &l) == 0 && err == 0) ? 0 : -1;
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
  if (fd_ < 0) return enter_backoff();
  connects_.fetch_add(1, std::memory_order_relaxed);
  connected_.store(true, std::memory_order_release);
}

void TcpScanner::enter_backoff() {
  next_attempt_ = clock_.now() + delay_;
  delay_ = std::min(delay_ * 2, opt_.reconnect_max);
}

void TcpScanner::reset_connection() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  connected_.store(false, std::memory_order_release);
  resets_.fetch_add(1, std::memory_order_relaxed);
  enter_backoff();
}

TcpScanner::Io TcpScanner::wait_fd(short events, Nanos deadline) {
  for (;;) {
    if (quit_.load(std::memory_order_acquire)) return Io::Quit;
    const Nanos now = clock_.now();
    if (now >= deadline) return Io::Timeout;
    pollfd p[2] = {{fd_, events, 0}, {wake_fd_, POLLIN, 0}};
    const int n = ::poll(p, 2, poll_ms(deadline - now));
    if (n < 0 && errno != EINTR) return Io::Closed;
    if (n <= 0) continue;
    if ((p[1].revents & POLLIN) != 0) drain_wake();
    if (p[0].revents != 0) return Io::Ok;  // ready, or an error the next call reports
  }
}

TcpScanner::Io TcpScanner::read_exact(void* buf, std::size_t n, Nanos deadline) {
  auto* p = static_cast<char*>(buf);
  while (n > 0) {
    const ssize_t r = ::recv(fd_, p, n, MSG_DONTWAIT);
    if (r > 0) {
      p += r;
      n -= static_cast<std::size_t>(r);
      continue;
    }
    if (r == 0) return Io::Closed;
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return Io::Closed;
    if (Io w = wait_fd(POLLIN, deadline); w != Io::Ok) return w;
  }
  return Io::Ok;
}

TcpScanner::Io TcpScanner::write_all(const void* buf, std::size_t n, Nanos deadline) {
  const auto* p = static_cast<const char*>(buf);
  while (n > 0) {
    const ssize_t r = ::send(fd_, p, n, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r > 0) {
      p += r;
      n -= static_cast<std::size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return Io::Closed;
    if (Io w = wait_fd(POLLOUT, deadline); w != Io::Ok) return w;
  }
  return Io::Ok;
}

TcpScanner::Io TcpScanner::discard(std::size_t n, Nanos deadline) {
  while (n > 0) {
    const std::size_t k = std::min(n, scratch_.size());
    if (Io r = read_exact(scratch_.data(), k, deadline); r != Io::Ok) return r;
    n -= k;
  }
  return Io::Ok;
}

}  // namespace ovicut::hal
