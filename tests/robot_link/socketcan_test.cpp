// SocketCanBus on a real kernel CAN stack (vcan). This machine's kernel has
// no CAN: every test here skips with a message saying so, and the qemu
// harness (tests/kernel, docs/robot-link.md) runs them for real in a guest.
// Interface: $OVICUT_VCAN, default vcan0.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/linux/socketcan_bus.hpp"

namespace ovicut::hal {
namespace {

std::string vcan() {
  const char* e = std::getenv("OVICUT_VCAN");
  return e && *e ? e : "vcan0";
}

// Empty when vcan is usable, else why not.
std::string vcan_unavailable() {
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0)
    return "vcan unavailable here: no CAN support in this kernel (socket(PF_CAN): " +
           std::string(std::strerror(errno)) + ")";
  ::close(s);
  if (if_nametoindex(vcan().c_str()) == 0) return "vcan unavailable here: no interface " + vcan();
  return {};
}

#define REQUIRE_VCAN()                                                                        \
  do {                                                                                        \
    const std::string why = vcan_unavailable();                                               \
    if (!why.empty()) GTEST_SKIP() << why << " (the qemu harness runs this test in a guest)"; \
  } while (0)

SocketCanOptions options() {
  SocketCanOptions o;
  o.interface = vcan();
  o.tx_ring = 256;
  return o;
}

bool receive_within(SocketCanBus& b, CanFrame& f, int ms) {
  for (int i = 0; i < ms; ++i) {
    if (b.receive(f)) return true;
    b.wait_readable(1);
  }
  return b.receive(f);
}

bool set_up(const std::string& name, bool up) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
  bool ok = ioctl(s, SIOCGIFFLAGS, &ifr) == 0;
  if (ok) {
    if (up)
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
    else
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags & ~IFF_UP);
    ok = ioctl(s, SIOCSIFFLAGS, &ifr) == 0;
  }
  ::close(s);
  return ok;
}

TEST(SocketCan, SendReceiveWithMonotonicStamps) {
  REQUIRE_VCAN();
  SystemClock clock;
  SocketCanBus a(options(), clock), b(options(), clock);
  ASSERT_TRUE(a.open());
  ASSERT_TRUE(b.open());
  const Nanos t0 = clock.now();
  for (std::uint8_t i = 0; i < 10; ++i) {
    CanFrame f;
    f.id = 0x321;
    f.dlc = 3;
    f.data = {i, 2, 3};
    ASSERT_EQ(a.send(f), SendResult::Sent);
  }
  Nanos last = t0;
  for (std::uint8_t i = 0; i < 10; ++i) {
    CanFrame f;
    ASSERT_TRUE(receive_within(b, f, 500)) << "frame " << int(i);
    EXPECT_EQ(f.id, 0x321u);
    EXPECT_EQ(f.dlc, 3);
    EXPECT_EQ(f.data[0], i);
    EXPECT_FALSE(f.error);
    EXPECT_GE(f.stamp, last);
    last = f.stamp;
  }
  EXPECT_LE(last, clock.now());
  CanFrame f;
  EXPECT_FALSE(a.receive(f));  // no own frames
  EXPECT_EQ(a.counters().tx_frames, 10u);
  EXPECT_EQ(b.counters().rx_frames, 10u);
  EXPECT_EQ(b.state(), BusState::ErrorActive);
}

TEST(SocketCan, ReceiveFilters) {
  REQUIRE_VCAN();
  SystemClock clock;
  SocketCanBus a(options(), clock), b(options(), clock);
  ASSERT_TRUE(a.open());
  ASSERT_TRUE(b.open());
  const CanFilter flt[] = {{0x120, 0x7F0, false}};
  ASSERT_TRUE(b.set_filters(flt));
  CanFrame f;
  f.dlc = 1;
  for (std::uint32_t id : {0x125u, 0x135u, 0x12Fu}) {
    f.id = id;
    ASSERT_EQ(a.send(f), SendResult::Sent);
  }
  f.id = 0x125;
  f.extended = true;  // same bits, 29-bit: must not pass an 11-bit filter
  ASSERT_EQ(a.send(f), SendResult::Sent);
  CanFrame g;
  ASSERT_TRUE(receive_within(b, g, 500));
  EXPECT_EQ(g.id, 0x125u);
  ASSERT_TRUE(receive_within(b, g, 500));
  EXPECT_EQ(g.id, 0x12Fu);
  EXPECT_FALSE(g.extended);
  EXPECT_FALSE(receive_within(b, g, 50));
}

TEST(SocketCan, InvalidFrameRefused) {
  REQUIRE_VCAN();
  SystemClock clock;
  SocketCanBus a(options(), clock);
  ASSERT_TRUE(a.open());
  CanFrame f;
  f.id = 0x800;
  EXPECT_EQ(a.send(f), SendResult::Error);
  f.id = 1;
  f.dlc = 9;
  EXPECT_EQ(a.send(f), SendResult::Error);
}

TEST(SocketCan, InjectedErrorFramesDriveTheBusState) {
  REQUIRE_VCAN();
  SystemClock clock;
  SocketCanBus b(options(), clock);
  ASSERT_TRUE(b.open());
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(vcan().c_str()));
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  auto inject = [&](canid_t cls, std::uint8_t ctrl) {
    can_frame k{};
    k.can_id = CAN_ERR_FLAG | cls;
    k.len = CAN_ERR_DLC;
    k.data[1] = ctrl;
    return ::write(s, &k, sizeof k) == static_cast<ssize_t>(sizeof k);
  };
  if (!inject(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)) {
    ::close(s);
    GTEST_SKIP() << "this kernel refuses to send error frames on vcan: covered by the decoder test";
  }
  CanFrame f;
  if (!receive_within(b, f, 500)) {
    ::close(s);
    GTEST_SKIP() << "vcan did not pass an injected error frame: covered by the decoder test";
  }
  EXPECT_TRUE(f.error);
  EXPECT_EQ(b.state(), BusState::ErrorPassive);
  ASSERT_TRUE(inject(CAN_ERR_BUSOFF, 0));
  ASSERT_TRUE(receive_within(b, f, 500));
  EXPECT_EQ(b.state(), BusState::BusOff);
  EXPECT_EQ(b.counters().bus_off_events, 1u);
  ASSERT_TRUE(inject(CAN_ERR_RESTARTED, 0));
  ASSERT_TRUE(receive_within(b, f, 500));
  EXPECT_EQ(b.state(), BusState::ErrorActive);
  EXPECT_EQ(b.counters().error_frames, 3u);
  ::close(s);
}

TEST(SocketCan, FloodKeepsOrderThroughTheTxRing) {
  REQUIRE_VCAN();
  SystemClock clock;
  SocketCanBus a(options(), clock), b(options(), clock);
  ASSERT_TRUE(a.open());
  ASSERT_TRUE(b.open());
  std::uint32_t sent = 0, next = 0, no_room = 0;
  for (int i = 0; i < 20000 && sent < 5000; ++i) {
    CanFrame f;
    f.id = 0x42;
    f.dlc = 4;
    std::memcpy(f.data.data(), &sent, 4);
    const SendResult r = a.send(f);
    ASSERT_NE(r, SendResult::Error);
    if (r == SendResult::Sent)
      ++sent;
    else
      ++no_room;
    CanFrame g;
    while (b.receive(g)) {
      std::uint32_t v = 0;
      std::memcpy(&v, g.data.data(), 4);
      ASSERT_EQ(v, next) << "out of order";
      ++next;
    }
  }
  for (int i = 0; i < 2000 && next < sent; ++i) {
    a.service();
    CanFrame g;
    if (!receive_within(b, g, 1)) continue;
    std::uint32_t v = 0;
    std::memcpy(&v, g.data.data(), 4);
    ASSERT_EQ(v, next);
    ++next;
  }
  EXPECT_EQ(next, sent);
  EXPECT_EQ(a.counters().tx_no_room, no_room);
}

TEST(SocketCan, LinkDownAndUpSurvived) {
  REQUIRE_VCAN();
  ManualClock clock(ms_to_ns(1000));
  SocketCanBus a(options(), clock), b(options(), clock);
  ASSERT_TRUE(a.open());
  ASSERT_TRUE(b.open());
  if (!set_up(vcan(), false)) GTEST_SKIP() << "cannot set " << vcan() << " down here (needs CAP_NET_ADMIN)";
  CanFrame f;
  f.id = 0x77;
  f.dlc = 1;
  EXPECT_EQ(a.send(f), SendResult::Error);
  EXPECT_FALSE(a.link_up());
  EXPECT_EQ(a.counters().link_down_events, 1u);
  CanFrame g;
  (void)b.receive(g);  // b learns of it on its next read
  EXPECT_FALSE(b.link_up());
  // Still down: the reopen fails and backs off.
  clock.advance(ms_to_ns(100));
  a.service();
  EXPECT_FALSE(a.link_up());
  ASSERT_TRUE(set_up(vcan(), true));
  clock.advance(ms_to_ns(150));
  a.service();
  EXPECT_FALSE(a.link_up()) << "back-off doubled to 200 ms";
  clock.advance(ms_to_ns(60));
  a.service();
  b.service();
  ASSERT_TRUE(a.link_up());
  ASSERT_TRUE(b.link_up());
  EXPECT_EQ(a.counters().reopens, 1u);
  EXPECT_EQ(a.send(f), SendResult::Sent);
  ASSERT_TRUE(receive_within(b, g, 500));
  EXPECT_EQ(g.id, 0x77u);
}

}  // namespace
}  // namespace ovicut::hal
