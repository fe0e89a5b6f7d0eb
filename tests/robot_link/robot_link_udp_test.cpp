// RobotLink in this process, the robot simulator in another (fork/exec of
// robot_link_vcan_robot), the frames in UDP datagrams on 127.0.0.1.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "link_fixture.hpp"
#include "scenario.hpp"
#include "hal/linux/udp_can_bus.hpp"

#ifndef OVICUT_ROBOT_PROGRAM
#error "OVICUT_ROBOT_PROGRAM: path of robot_link_vcan_robot"
#endif

namespace ovicut::test {
namespace {

struct Child {
  pid_t pid = -1;
  ~Child() { stop(); }
  int stop() {
    if (pid <= 0) return -1;
    int status = 0;
    // Bounded: it ends by itself 1.5 s after our heartbeat stops; else SIGTERM.
    for (int i = 0; i < 300; ++i) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return status;
      }
      usleep(10000);
    }
    kill(pid, SIGTERM);
    waitpid(pid, &status, 0);
    pid = -1;
    return status;
  }
};

TEST(RobotLinkUdp, EveryCommandAcrossTwoProcesses) {
  hal::SystemClock clock;
  hal::UdpCanBus bus(clock);
  ASSERT_TRUE(bus.open("127.0.0.1:0", "127.0.0.1:0"));  // the robot's port is learnt from its first datagram
  const std::string remote = "127.0.0.1:" + std::to_string(bus.local_port());
  Child child;
  child.pid = fork();
  ASSERT_GE(child.pid, 0);
  if (child.pid == 0) {
    execl(OVICUT_ROBOT_PROGRAM, OVICUT_ROBOT_PROGRAM, "--udp", "127.0.0.1:0", remote.c_str(), "--seconds", "40",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  struct AllowAll final : drivers::CommandGate {
    bool permit(const drivers::RobotLink&, drivers::RobotCommand, int) override { return true; }
  } gate;
  drivers::RobotLink link(link_config(), bus, gate);
  ASSERT_TRUE(link.configure().has_value());
  const hal::Nanos start = clock.now();
  hal::Nanos bump = 0;
  auto tick = [&] {
    bus.wait_readable(1);
    const hal::Nanos now = clock.now();
    link.step(now);
    if (now - start > hal::ms_to_ns(30000)) bump += hal::ms_to_ns(3600000);  // bounded
    return now + bump;
  };
  const ScenarioResult r = run_link_scenario(link, robot_config(), tick);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(bus.peer_known());
  EXPECT_EQ(link.counters().rx_bad_crc, 0u);
  EXPECT_EQ(bus.counters().rx_malformed, 0u);
  const int status = child.stop();  // our heartbeat has stopped: it ends by itself
  EXPECT_TRUE(WIFEXITED(status)) << "robot process did not end by itself";
  if (WIFEXITED(status)) {
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
}

TEST(RobotLinkUdp, OnlyLoopbackAddresses) {
  hal::SystemClock clock;
  hal::UdpCanBus bus(clock);
  EXPECT_FALSE(bus.open("0.0.0.0:0", "127.0.0.1:9"));
  EXPECT_FALSE(bus.open("127.0.0.1:0", "10.0.0.1:9"));
  EXPECT_FALSE(bus.open("127.0.0.1", "127.0.0.1:9"));
  EXPECT_FALSE(bus.open("127.0.0.1:70000", "127.0.0.1:9"));
  EXPECT_TRUE(bus.open("127.0.0.1:0", "127.0.0.1:9"));
}

TEST(RobotLinkUdp, GarbageDatagramsAreCountedAndDropped) {
  hal::SystemClock clock;
  hal::UdpCanBus a(clock), b(clock);
  ASSERT_TRUE(b.open("127.0.0.1:0", "127.0.0.1:0"));
  const std::string to_b = "127.0.0.1:" + std::to_string(b.local_port());
  ASSERT_TRUE(a.open("127.0.0.1:0", to_b));
  hal::CanFrame f;
  f.id = 0x123;
  f.dlc = 2;
  f.data[0] = 0xAB;
  ASSERT_EQ(a.send(f), hal::SendResult::Sent);
  hal::CanFrame g;
  bool got = false;
  for (int i = 0; i < 500 && !(got = b.receive(g)); ++i) b.wait_readable(1);
  ASSERT_TRUE(got);
  EXPECT_EQ(g.id, 0x123u);
  EXPECT_EQ(g.data[0], 0xAB);
  EXPECT_GT(g.stamp, 0);
  // A stranger on another port is ignored now that the peer is known.
  hal::UdpCanBus c(clock);
  ASSERT_TRUE(c.open("127.0.0.1:0", to_b));
  ASSERT_EQ(c.send(f), hal::SendResult::Sent);
  for (int i = 0; i < 50; ++i) {
    b.wait_readable(1);
    EXPECT_FALSE(b.receive(g));
  }
  EXPECT_EQ(b.counters().rx_malformed, 1u);
  // b answers a.
  ASSERT_EQ(b.send(f), hal::SendResult::Sent);
  for (int i = 0; i < 500 && !(got = a.receive(g)); ++i) a.wait_readable(1);
  EXPECT_TRUE(got);
}

}  // namespace
}  // namespace ovicut::test
