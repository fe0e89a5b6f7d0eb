// vcan_smoke: proves the kernel harness itself, with nothing of ovicut but the
// kernel's CAN_RAW API. Runs inside the qemu guest (scripts/kernel/), where
// vcan0 exists and is up; on a host without vcan it exits 2 ("not runnable").
//
// Checks, each printed as `CHECK <name> ok` or `CHECK <name> FAIL <why>`:
//   filter      a receive filter passes the wanted id and drops another one;
//   loopback    a second socket on the same interface sees a sent frame, the
//               sender sees it too once CAN_RAW_RECV_OWN_MSGS is set;
//   err_filter  CAN_RAW_ERR_FILTER is accepted and reads back;
//   err_inject  a frame with CAN_ERR_FLAG written to vcan reaches a socket
//               whose error mask asks for it, and no socket without one.
//               If vcan does not pass it, the program says so (INFO line) and
//               the check is not counted: vcan raises no bus errors itself.
//   link_down   with vcan0 set down, send fails with ENETDOWN and a bound
//               socket reports ENETDOWN; after up again frames flow.
// Exit code: number of failed checks (0 = all passed), 2 = vcan0 missing.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace {

constexpr const char* kIface = "vcan0";
constexpr int kPollMs = 200;  // a frame on vcan arrives in microseconds

int g_failures = 0;

void check(const char* name, bool ok, const char* why) {
  if (ok) {
    std::printf("CHECK %s ok\n", name);
  } else {
    std::printf("CHECK %s FAIL %s\n", name, why);
    ++g_failures;
  }
}

class Socket {
 public:
  Socket() : fd_(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW)) {}
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

bool bind_to(const Socket& s, int ifindex) {
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  return ::bind(s.fd(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
}

bool send_frame(const Socket& s, canid_t id, unsigned char fill) {
  can_frame f{};
  f.can_id = id;
  f.len = 8;
  std::memset(f.data, fill, sizeof f.data);
  return ::write(s.fd(), &f, sizeof f) == static_cast<ssize_t>(sizeof f);
}

// Waits up to kPollMs for one frame; false on timeout or error (errno kept).
bool recv_frame(const Socket& s, can_frame& out) {
  pollfd p{s.fd(), POLLIN, 0};
  if (::poll(&p, 1, kPollMs) <= 0) return false;
  return ::read(s.fd(), &out, sizeof out) == static_cast<ssize_t>(sizeof out);
}

// Drains whatever is queued so that one check does not see another's frames.
void drain(const Socket& s) {
  can_frame f{};
  for (int i = 0; i < 1000 && ::read(s.fd(), &f, sizeof f) > 0; ++i) {
  }
}

bool set_link(bool up) {
  Socket ctl;
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", kIface);
  if (::ioctl(ctl.fd(), SIOCGIFFLAGS, &ifr) != 0) return false;
  if (up) {
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
  } else {
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags & ~IFF_UP);
  }
  return ::ioctl(ctl.fd(), SIOCSIFFLAGS, &ifr) == 0;
}

void check_filter(const Socket& tx, const Socket& rx) {
  can_filter filt{0x123, CAN_SFF_MASK};
  bool ok = ::setsockopt(rx.fd(), SOL_CAN_RAW, CAN_RAW_FILTER, &filt, sizeof filt) == 0;
  ok = ok && send_frame(tx, 0x124, 0x24) && send_frame(tx, 0x123, 0x23);
  can_frame f{};
  const bool got = ok && recv_frame(rx, f);
  check("filter", got && f.can_id == 0x123 && f.data[0] == 0x23, "expected only 0x123 behind a filter for 0x123");
  can_frame extra{};
  check("filter_drops", !recv_frame(rx, extra), "a frame passed that the filter should drop");
}

void check_loopback(const Socket& tx, const Socket& rx) {
  const int on = 1;
  bool ok = ::setsockopt(tx.fd(), SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) == 0;
  ok = ok && send_frame(tx, 0x123, 0x5A);
  can_frame f{};
  check("loopback_other", ok && recv_frame(rx, f) && f.data[7] == 0x5A, "second socket did not see the frame");
  can_frame own{};
  check("loopback_own", ok && recv_frame(tx, own) && own.can_id == 0x123,
        "sender did not see its own frame with RECV_OWN_MSGS");
  const int off = 0;
  ::setsockopt(tx.fd(), SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &off, sizeof off);
  drain(tx);
}

void check_error_frames(const Socket& tx, const Socket& rx, const Socket& plain) {
  const can_err_mask_t mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_BUSERROR;
  const bool set = ::setsockopt(rx.fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) == 0;
  can_err_mask_t back = 0;
  socklen_t len = sizeof back;
  const bool got = ::getsockopt(rx.fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &back, &len) == 0;
  check("err_filter", set && got && back == mask, "CAN_RAW_ERR_FILTER not accepted or not read back");

  drain(rx);
  drain(plain);
  // A bus-off error frame as a controller driver would raise it.
  if (!send_frame(tx, CAN_ERR_FLAG | CAN_ERR_BUSOFF, 0)) {
    std::printf("INFO err_inject: write of an error frame refused (errno %d %s)\n", errno, std::strerror(errno));
    return;
  }
  can_frame f{};
  if (!recv_frame(rx, f)) {
    std::printf(
        "INFO err_inject: vcan did not pass an injected error frame; "
        "error-state handling is tested through the decoder only\n");
    return;
  }
  std::printf("INFO err_inject: vcan passes injected error frames\n");
  check("err_inject", (f.can_id & CAN_ERR_FLAG) != 0 && (f.can_id & CAN_ERR_BUSOFF) != 0,
        "received frame is not the bus-off error frame");
  can_frame leaked{};
  check("err_inject_masked", !recv_frame(plain, leaked), "a socket without an error mask received an error frame");
}

void check_link_down(const Socket& tx, const Socket& rx) {
  drain(rx);
  if (!set_link(false)) {
    check("link_down", false, "could not set vcan0 down (not root?)");
    return;
  }
  errno = 0;
  const bool sent = send_frame(tx, 0x123, 1);
  const int send_err = errno;
  check("link_down_send", !sent && send_err == ENETDOWN, "send on a down link did not fail with ENETDOWN");
  // The kernel flags every bound socket with ENETDOWN (raw_notify NETDEV_DOWN).
  int so_err = 0;
  socklen_t len = sizeof so_err;
  ::getsockopt(rx.fd(), SOL_SOCKET, SO_ERROR, &so_err, &len);
  check("link_down_sockerr", so_err == ENETDOWN, "bound socket did not report ENETDOWN");

  check("link_up", set_link(true), "could not set vcan0 up again");
  can_frame f{};
  const bool flowing = send_frame(tx, 0x123, 2) && recv_frame(rx, f) && f.data[0] == 2;
  check("link_up_flow", flowing, "frames do not flow on the same sockets after link up");
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const unsigned idx = ::if_nametoindex(kIface);
  if (idx == 0) {
    std::printf("vcan_smoke: no interface %s here (needs the kernel guest): not run\n", kIface);
    return 2;
  }
  const int ifindex = static_cast<int>(idx);
  Socket tx;
  Socket rx;
  Socket plain;
  if (tx.fd() < 0 || rx.fd() < 0 || plain.fd() < 0 || !bind_to(tx, ifindex) || !bind_to(rx, ifindex) ||
      !bind_to(plain, ifindex)) {
    std::printf("vcan_smoke: CAN_RAW socket/bind failed: %s\n", std::strerror(errno));
    return 3;
  }
  check_filter(tx, rx);
  check_loopback(tx, rx);
  check_error_frames(tx, rx, plain);
  check_link_down(tx, rx);
  std::printf("vcan_smoke: %d check(s) failed\n", g_failures);
  return g_failures;
}
