// sd_notify by hand, against a datagram socket the test binds.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "app/runtime/sd_notify.hpp"
#include "temp_dir.hpp"

using namespace ovicut::app;
using ovicut::test::TempDir;
using namespace std::chrono_literals;

namespace {
// Binds a datagram socket at `name` ('@' = abstract) and sets NOTIFY_SOCKET.
class NotifySink {
 public:
  explicit NotifySink(const std::string& name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, name.c_str(), name.size());
    if (name[0] == '@') a.sun_path[0] = '\0';
    const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    ok_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&a), len) == 0;
    ::setenv("NOTIFY_SOCKET", name.c_str(), 1);
  }
  ~NotifySink() {
    ::unsetenv("NOTIFY_SOCKET");
    ::close(fd_);
  }
  [[nodiscard]] bool ok() const { return ok_; }
  // One datagram within timeout, or "" if none.
  std::string next(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return "";
    char b[512];
    const ssize_t n = ::recv(fd_, b, sizeof b, 0);
    return n > 0 ? std::string(b, static_cast<std::size_t>(n)) : "";
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};
}  // namespace

TEST(SdNotify, NotConfiguredWithoutNotifySocket) {
  ::unsetenv("NOTIFY_SOCKET");
  EXPECT_EQ(notify_ready(), NotifyResult::NotConfigured);
  ::setenv("NOTIFY_SOCKET", "relative/path", 1);
  EXPECT_EQ(notify_ready(), NotifyResult::Failed);
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(SdNotify, SendsToAFilesystemSocket) {
  TempDir d;
  NotifySink sink(d.file("notify"));
  ASSERT_TRUE(sink.ok());
  EXPECT_EQ(notify_ready(), NotifyResult::Sent);
  EXPECT_EQ(sink.next(1000), "READY=1");
  EXPECT_EQ(notify_status("Execute, carcass 17"), NotifyResult::Sent);
  EXPECT_EQ(sink.next(1000), "STATUS=Execute, carcass 17");
  EXPECT_EQ(notify_stopping(), NotifyResult::Sent);
  EXPECT_EQ(sink.next(1000), "STOPPING=1");
}

TEST(SdNotify, SendsToAnAbstractSocket) {
  NotifySink sink("@ovicut-test-notify-" + std::to_string(::getpid()));
  ASSERT_TRUE(sink.ok());
  EXPECT_EQ(notify_watchdog(), NotifyResult::Sent);
  EXPECT_EQ(sink.next(1000), "WATCHDOG=1");
}

TEST(SdNotify, NoListenerIsAFailure) {
  TempDir d;
  ::setenv("NOTIFY_SOCKET", d.file("nobody").c_str(), 1);
  EXPECT_EQ(notify_ready(), NotifyResult::Failed);
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(SdNotify, WatchdogPeriodFromTheEnvironment) {
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
  EXPECT_EQ(watchdog_period().count(), 0);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  EXPECT_EQ(watchdog_period(), 2s);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  EXPECT_EQ(watchdog_period(), 2s);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  EXPECT_EQ(watchdog_period().count(), 0) << "meant for another process";
  ::unsetenv("WATCHDOG_PID");
  ::setenv("WATCHDOG_USEC", "2s", 1);
  EXPECT_EQ(watchdog_period().count(), 0) << "malformed";
  ::unsetenv("WATCHDOG_USEC");
}

TEST(SdNotify, FeederPingsOnlyWhileTheCycleKicks) {
  TempDir d;
  NotifySink sink(d.file("notify"));
  ASSERT_TRUE(sink.ok());
  WatchdogFeeder feeder(40ms);  // pings every 20 ms if kicked
  feeder.start();
  std::string got;
  for (int i = 0; i < 200 && got.empty(); ++i) {
    feeder.kick();
    got = sink.next(10);
  }
  EXPECT_EQ(got, "WATCHDOG=1");
  // The cycle stalls: at most one more ping (for a kick already counted), then none.
  while (!sink.next(60).empty()) {
  }
  const auto pings = feeder.pings();
  EXPECT_EQ(sink.next(200), "") << "no ping without a kick";
  EXPECT_EQ(feeder.pings(), pings);
  feeder.kick();
  EXPECT_EQ(sink.next(1000), "WATCHDOG=1") << "pings resume with the cycle";
  const auto t0 = std::chrono::steady_clock::now();
  feeder.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
}

TEST(SdNotify, FeederWithoutAPeriodDoesNothing) {
  WatchdogFeeder feeder(std::chrono::microseconds(0));
  feeder.start();
  feeder.kick();
  feeder.stop();
  EXPECT_EQ(feeder.pings(), 0U);
}
