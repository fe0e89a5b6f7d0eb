#include "hal/linux/udp_can_bus.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <string>

namespace ovicut::hal {
namespace {

constexpr std::uint8_t kMagic[4] = {'O', 'V', 'C', '1'};

void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// "127.0.0.1:5000" -> address and port in network order; loopback only.
bool parse_endpoint(std::string_view s, std::uint32_t& addr, std::uint16_t& port) {
  const auto colon = s.rfind(':');
  if (colon == std::string_view::npos) return false;
  const std::string host(s.substr(0, colon));
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  if ((ntohl(a.s_addr) >> 24) != 127) return false;
  unsigned p = 0;
  const auto ps = s.substr(colon + 1);
  const auto r = std::from_chars(ps.data(), ps.data() + ps.size(), p);
  if (r.ec != std::errc{} || r.ptr != ps.data() + ps.size() || p > 65535) return false;
  addr = a.s_addr;
  port = htons(static_cast<std::uint16_t>(p));
  return true;
}

}  // namespace

void encode_udp_can(const hal::CanFrame& f, std::uint32_t counter, std::uint8_t* out) {
  std::memset(out, 0, kUdpCanDatagramSize);
  std::memcpy(out, kMagic, 4);
  put32(out + 4, counter);
  put32(out + 8, f.id);
  out[12] = f.dlc;
  out[13] = static_cast<std::uint8_t>((f.extended ? 1u : 0u) | (f.rtr ? 2u : 0u) | (f.error ? 4u : 0u));
  for (std::size_t i = 0; i < f.dlc && i < 8; ++i) out[16 + i] = f.data[i];
}

bool decode_udp_can(const std::uint8_t* d, std::size_t n, hal::CanFrame& out, std::uint32_t& counter) {
  if (n != kUdpCanDatagramSize || std::memcmp(d, kMagic, 4) != 0) return false;
  const std::uint8_t dlc = d[12], flags = d[13];
  if (dlc > 8 || (flags & ~7u) != 0 || d[14] != 0 || d[15] != 0) return false;
  for (std::size_t i = dlc; i < 8; ++i)
    if (d[16 + i] != 0) return false;
  hal::CanFrame f;
  f.id = get32(d + 8);
  f.dlc = dlc;
  f.extended = flags & 1u;
  f.rtr = flags & 2u;
  f.error = flags & 4u;
  if (!f.error && !hal::can_frame_valid(f)) return false;
  if (f.error && f.id > hal::kCanExtIdMask) return false;
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = d[16 + i];
  out = f;
  counter = get32(d + 4);
  return true;
}

UdpCanBus::~UdpCanBus() { close(); }

void UdpCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Expected<void, OsError> UdpCanBus::open(std::string_view local, std::string_view remote) {
  close();
  std::uint32_t la = 0;
  std::uint16_t lp = 0;
  if (!parse_endpoint(local, la, lp)) return unexpected(OsError{EINVAL, "local address (127.x.x.x:PORT)"});
  if (!parse_endpoint(remote, peer_addr_, peer_port_))
    return unexpected(OsError{EINVAL, "remote address (127.x.x.x:PORT)"});
  peer_known_ = peer_port_ != 0;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return unexpected(OsError{errno, "socket"});
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = la;
  a.sin_port = lp;
  if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0) {
    const int e = errno;
    close();
    return unexpected(OsError{e, "bind"});
  }
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  local_port_ = ntohs(a.sin_port);
  return {};
}

hal::SendResult UdpCanBus::send(const hal::CanFrame& f) {
  if (fd_ < 0 || !peer_known_ || !hal::can_frame_valid(f)) {
    ++counters_.tx_errors;
    return hal::SendResult::Error;
  }
  std::uint8_t buf[kUdpCanDatagramSize];
  encode_udp_can(f, tx_counter_, buf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = peer_addr_;
  a.sin_port = peer_port_;
  const ssize_t n = ::sendto(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  if (n == static_cast<ssize_t>(sizeof buf)) {
    ++tx_counter_;
    ++counters_.tx_frames;
    return hal::SendResult::Sent;
  }
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) {
    ++counters_.tx_no_room;
    return hal::SendResult::NoRoom;
  }
  ++counters_.tx_errors;
  return hal::SendResult::Error;
}

bool UdpCanBus::receive(hal::CanFrame& out) {
  if (fd_ < 0) return false;
  // Bounded: a flood of foreign or filtered datagrams costs at most this much per call.
  for (int tries = 0; tries < 64; ++tries) {
    std::uint8_t buf[64];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return false;
    if (peer_known_ && (from.sin_addr.s_addr != peer_addr_ || from.sin_port != peer_port_)) {
      ++counters_.rx_malformed;
      continue;
    }
    hal::CanFrame f;
    std::uint32_t counter = 0;
    if (!decode_udp_can(buf, static_cast<std::size_t>(n), f, counter)) {
      ++counters_.rx_malformed;
      continue;
    }
    if (!peer_known_) {
      if ((ntohl(from.sin_addr.s_addr) >> 24) != 127) {
        ++counters_.rx_malformed;
        continue;
      }
      peer_known_ = true;
      peer_addr_ = from.sin_addr.s_addr;
      peer_port_ = from.sin_port;
    }
    if (rx_counter_valid_ && counter != rx_counter_ + 1) lost_ += counter > rx_counter_ ? counter - rx_counter_ - 1 : 0;
    rx_counter_ = counter;
    rx_counter_valid_ = true;
    if (!hal::can_filter_pass({filters_.data(), n_filters_}, f)) continue;
    f.stamp = clock_.now();
    if (f.error) ++counters_.error_frames;
    ++counters_.rx_frames;
    out = f;
    return true;
  }
  return false;
}

bool UdpCanBus::set_filters(std::span<const hal::CanFilter> filters) {
  if (filters.size() > hal::kMaxCanFilters) return false;
  n_filters_ = filters.size();
  for (std::size_t i = 0; i < n_filters_; ++i) filters_[i] = filters[i];
  return true;
}

bool UdpCanBus::wait_readable(int timeout_ms) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return poll(&p, 1, timeout_ms) > 0;
}

}  // namespace ovicut::hal
