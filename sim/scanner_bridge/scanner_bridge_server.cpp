#include "sim/scanner_bridge/scanner_bridge_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace ovicut::sim {
namespace {

constexpr std::uint32_t kKindCloud = 1, kKindTarget = 2, kKindError = 3;
constexpr std::size_t kMaxLine = 64;

void put_u32(std::vector<char>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

void put_bytes(std::vector<char>& b, const void* p, std::size_t n) {
  const auto* c = static_cast<const char*>(p);
  b.insert(b.end(), c, c + n);
}

}  // namespace

ScannerBridgeServer::ScannerBridgeServer(std::uint16_t port) : port_(port) {}

ScannerBridgeServer::~ScannerBridgeServer() { stop(); }

Expected<std::uint16_t, int> ScannerBridgeServer::start() {
  if (thread_.joinable()) return port_;
  auto port = listener_.open(port_, 4);
  if (!port) return port;
  port_ = *port;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
  return port_;
}

void ScannerBridgeServer::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true);
  listener_.wake();
  thread_.join();
  close_client();
  listener_.close();
}

void ScannerBridgeServer::set_cloud_source(CloudSource source) {
  std::lock_guard<std::mutex> lock(mu_);
  source_ = std::move(source);
}

void ScannerBridgeServer::set_target(const Pose& target) {
  std::lock_guard<std::mutex> lock(mu_);
  target_ = target;
}

void ScannerBridgeServer::set_error_text(std::string text) {
  std::lock_guard<std::mutex> lock(mu_);
  error_text_ = std::move(text);
}

void ScannerBridgeServer::inject(BridgeFault fault, int times) {
  std::lock_guard<std::mutex> lock(mu_);
  fault_ = fault;
  fault_times_ = times;
}

void ScannerBridgeServer::close_client() {
  if (client_fd_ >= 0) ::close(client_fd_);
  client_fd_ = -1;
  line_.clear();
}

void ScannerBridgeServer::run() {
  while (!stop_.load()) {
    pollfd p[3] = {{listener_.wake_fd(), POLLIN, 0}, {listener_.listen_fd(), POLLIN, 0}, {client_fd_, POLLIN, 0}};
    const int n = ::poll(p, client_fd_ >= 0 ? 3 : 2, 100);
    if (n <= 0) continue;
    if ((p[1].revents & POLLIN) != 0) {
      const int c = ::accept4(listener_.listen_fd(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (c >= 0) {
        close_client();
        client_fd_ = c;
        accepted_.fetch_add(1);
        continue;
      }
    }
    if (client_fd_ >= 0 && p[2].revents != 0) {
      char buf[256];
      const ssize_t r = ::recv(client_fd_, buf, sizeof buf, 0);
      if (r == 0 || (r < 0 && errno != EAGAIN && errno != EINTR)) {
        close_client();
        continue;
      }
      for (ssize_t i = 0; i < r && client_fd_ >= 0; ++i) {
        if (buf[i] == '\n') {
          const std::string line = line_;
          line_.clear();
          serve_line(line);
        } else if (line_.size() < kMaxLine) {
          line_ += buf[i];
        }
      }
    }
  }
}

void ScannerBridgeServer::serve_line(const std::string& line) {
  requests_.fetch_add(1);
  const bool scan = line.rfind("SCAN ", 0) == 0;
  const bool target = line.rfind("TARGET ", 0) == 0;
  const std::uint32_t seq = static_cast<std::uint32_t>(std::strtoul(line.c_str() + (scan     ? 5
                                                                                    : target ? 7
                                                                                             : 0),
                                                                    nullptr, 10));
  BridgeFault fault = BridgeFault::None;
  CloudSource source;
  Pose pose;
  std::string error_text;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (fault_times_ > 0) {
      fault = fault_;
      --fault_times_;
    }
    source = source_;
    pose = target_;
    error_text = error_text_;
  }
  if (fault == BridgeFault::NoAnswer) return;
  if (fault == BridgeFault::Close) return close_client();

  std::vector<char> payload;
  std::uint32_t kind = kKindError;
  if (!scan && !target) {
    error_text = "unknown request: " + line;
  } else if (fault != BridgeFault::ErrorReply && scan) {
    kind = kKindCloud;
    std::vector<cloud::Point> pts;
    if (source) source(seq, pts);
    for (const auto& q : pts) {
      const float xyz[3] = {q.x(), q.y(), q.z()};
      put_bytes(payload, xyz, sizeof xyz);
    }
    if (fault == BridgeFault::BadLength) payload.push_back('\0');
  } else if (fault != BridgeFault::ErrorReply) {
    kind = kKindTarget;
    const Mat4 m = pose.matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        const double v = m(r, c);
        put_bytes(payload, &v, sizeof v);
      }
  }
  if (kind == kKindError) put_bytes(payload, error_text.data(), error_text.size());

  std::vector<char> msg;
  put_bytes(msg, fault == BridgeFault::BadMagic ? "OVSX" : "OVSC", 4);
  put_u32(msg, fault == BridgeFault::WrongSeq ? seq + 1 : seq);
  put_u32(msg, kind);
  put_u32(msg, static_cast<std::uint32_t>(payload.size()));
  if (fault == BridgeFault::Truncated) {
    put_bytes(msg, payload.data(), payload.size() / 2);
    (void)send_all(msg);
    return close_client();
  }
  put_bytes(msg, payload.data(), payload.size());
  if (!send_all(msg)) close_client();
}

bool ScannerBridgeServer::send_all(const std::vector<char>& bytes) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  std::size_t off = 0;
  while (off < bytes.size()) {
    if (stop_.load() || std::chrono::steady_clock::now() > until) return false;
    const ssize_t r = ::send(client_fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
    if (r > 0) {
      off += static_cast<std::size_t>(r);
      continue;
    }
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    pollfd p[2] = {{client_fd_, POLLOUT, 0}, {listener_.wake_fd(), POLLIN, 0}};
    (void)::poll(p, 2, 50);
  }
  return true;
}

}  // namespace ovicut::sim
