#include "hal/linux/socketcan_bus.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/linux/socketcan_error.hpp"

namespace ovicut::hal {
namespace {

can_frame to_kernel(const CanFrame& f) {
  can_frame k{};
  k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u) | (f.error ? CAN_ERR_FLAG : 0u);
  k.len = f.dlc;
  std::memcpy(k.data, f.data.data(), f.dlc);
  return k;
}

bool is_link_error(int e) { return e == ENETDOWN || e == ENODEV || e == ENXIO || e == ENETUNREACH; }

}  // namespace

SocketCanBus::SocketCanBus(SocketCanOptions options, const Clock& clock) : opt_(std::move(options)), clock_(clock) {
  if (opt_.tx_ring == 0) opt_.tx_ring = 1;
  ring_.resize(opt_.tx_ring);
}

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  link_up_ = false;
  ring_count_ = 0;
}

Expected<void, OsError> SocketCanBus::open() {
  close();
  auto fail = [this](const char* what) {
    last_error_ = {errno, what};
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return unexpected(last_error_);
  };
  const unsigned index = if_nametoindex(opt_.interface.c_str());
  if (index == 0) return fail("if_nametoindex");
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail("socket(PF_CAN)");
  // The interface must be up: a socket bound to a down interface only says
  // ENETDOWN, and the reopen loop below is the one place that waits for it.
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, opt_.interface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFFLAGS, &ifr) < 0) return fail("SIOCGIFFLAGS");
  if ((ifr.ifr_flags & IFF_UP) == 0) {
    errno = ENETDOWN;
    return fail("interface down");
  }
  can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                            CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
#ifdef CAN_ERR_CNT
  err_mask |= CAN_ERR_CNT;
#endif
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
    return fail("CAN_RAW_ERR_FILTER");
  const int own = opt_.receive_own ? 1 : 0;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0) return fail("CAN_RAW_RECV_OWN_MSGS");
  if (auto r = apply_filters(); !r) return fail("CAN_RAW_FILTER");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("bind");
  link_up_ = true;
  if (opened_once_) ++counters_.reopens;
  opened_once_ = true;
  reopen_pending_ = false;
  backoff_ = 0;
  return {};
}

Expected<void, OsError> SocketCanBus::apply_filters() {
  if (fd_ < 0) return {};
  std::array<can_filter, kMaxCanFilters> k{};
  for (std::size_t i = 0; i < n_filters_; ++i) {
    const CanFilter& f = filters_[i];
    k[i].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    // Match the EFF and RTR flags too: an 11-bit filter must not pass 29-bit frames.
    k[i].can_mask = f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  const void* p = n_filters_ ? static_cast<const void*>(k.data()) : nullptr;
  // No filter = receive everything (the default single all-pass filter).
  can_filter all{0, 0};
  if (n_filters_ == 0) p = &all;
  const socklen_t len = static_cast<socklen_t>((n_filters_ ? n_filters_ : 1) * sizeof(can_filter));
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, p, len) < 0) {
    last_error_ = {errno, "CAN_RAW_FILTER"};
    return unexpected(last_error_);
  }
  return {};
}

bool SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  if (filters.size() > kMaxCanFilters) return false;
  n_filters_ = filters.size();
  for (std::size_t i = 0; i < n_filters_; ++i) filters_[i] = filters[i];
  return static_cast<bool>(apply_filters());
}

SocketCanBus::WriteResult SocketCanBus::write_frame(const CanFrame& f) {
  const can_frame k = to_kernel(f);
  const ssize_t n = ::write(fd_, &k, sizeof k);
  if (n == static_cast<ssize_t>(sizeof k)) return WriteResult::Ok;
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) return WriteResult::Full;
  if (n < 0 && is_link_error(errno)) {
    link_lost(errno, "write");
    return WriteResult::Down;
  }
  last_error_ = {n < 0 ? errno : EIO, "write"};
  return WriteResult::Failed;
}

void SocketCanBus::flush_ring() {
  while (ring_count_ > 0 && fd_ >= 0) {
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 0) <= 0 || (p.revents & POLLOUT) == 0) return;
    const WriteResult r = write_frame(ring_[ring_head_]);
    if (r == WriteResult::Full || r == WriteResult::Down) return;
    // Ok, or a frame the kernel refuses for good: either way it leaves the ring.
    if (r == WriteResult::Ok)
      ++counters_.tx_frames;
    else
      ++counters_.tx_errors;
    ring_head_ = (ring_head_ + 1) % ring_.size();
    --ring_count_;
  }
}

SendResult SocketCanBus::send(const CanFrame& f) {
  if (!can_frame_valid(f) || fd_ < 0 || !link_up_) {
    ++counters_.tx_errors;
    return SendResult::Error;
  }
  flush_ring();
  if (ring_count_ == 0) {
    switch (write_frame(f)) {
      case WriteResult::Ok:
        ++counters_.tx_frames;
        return SendResult::Sent;
      case WriteResult::Full:
        break;
      case WriteResult::Down:
      case WriteResult::Failed:
        ++counters_.tx_errors;
        return SendResult::Error;
    }
  }
  if (ring_count_ == ring_.size()) {
    ++counters_.tx_no_room;
    return SendResult::NoRoom;
  }
  ring_[(ring_head_ + ring_count_) % ring_.size()] = f;
  ++ring_count_;
  return SendResult::Sent;
}

bool SocketCanBus::receive(CanFrame& out) {
  service();
  if (fd_ < 0) return false;
  can_frame k{};
  const ssize_t n = ::read(fd_, &k, sizeof k);
  if (n < 0) {
    if (is_link_error(errno)) link_lost(errno, "read");
    return false;
  }
  if (n != static_cast<ssize_t>(sizeof k) || k.len > 8) {
    ++counters_.rx_malformed;
    return false;
  }
  out = CanFrame{};
  out.stamp = clock_.now();
  out.error = (k.can_id & CAN_ERR_FLAG) != 0;
  out.extended = (k.can_id & CAN_EFF_FLAG) != 0;
  out.rtr = (k.can_id & CAN_RTR_FLAG) != 0;
  out.id = out.error ? (k.can_id & CAN_ERR_MASK) : (k.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  out.dlc = k.len;
  std::memcpy(out.data.data(), k.data, k.len);
  ++counters_.rx_frames;
  if (out.error) {
    ++counters_.error_frames;
    const BusState before = state_;
    const CanErrorInfo info = decode_can_error(out.id, out.data);
    state_ = next_bus_state(state_, info);
    if (info.rx_overflow) ++counters_.rx_overruns;
    if (state_ == BusState::BusOff && before != BusState::BusOff) ++counters_.bus_off_events;
  }
  return true;
}

void SocketCanBus::link_lost(int err, const char* what) {
  last_error_ = {err, what};
  ++counters_.link_down_events;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  link_up_ = false;
  ring_count_ = 0;  // never send stale frames after the link returns
  backoff_ = opt_.reopen_min;
  next_reopen_ = clock_.now() + backoff_;
  reopen_pending_ = true;
}

void SocketCanBus::try_reopen() {
  if (!reopen_pending_ || clock_.now() < next_reopen_) return;
  const Nanos b = backoff_;
  if (open()) return;
  // open() reset the back-off bookkeeping only on success.
  reopen_pending_ = true;
  backoff_ = b * 2 > opt_.reopen_max ? opt_.reopen_max : b * 2;
  next_reopen_ = clock_.now() + backoff_;
}

void SocketCanBus::service() {
  try_reopen();
  flush_ring();
}

bool SocketCanBus::wait_readable(int timeout_ms) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace ovicut::hal
