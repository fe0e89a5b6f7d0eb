// The control channel: a real UNIX socket, a fake cycle thread answering.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "app/control/control_client.hpp"
#include "app/control/control_server.hpp"
#include "app/status/status_file_reader.hpp"
#include "temp_dir.hpp"

using namespace ovicut::app;
using ovicut::test::TempDir;
using namespace std::chrono_literals;

namespace {
// The control cycle's side: drains commands and answers; refuses Clear.
class FakeCycle {
 public:
  explicit FakeCycle(ControlServer& s) : s_(s), t_([this] { run(); }) {}
  ~FakeCycle() {
    stop_ = true;
    t_.join();
  }
  std::vector<ControlCommand> seen() {
    std::lock_guard<std::mutex> lk(mu_);
    return seen_;
  }

 private:
  void run() {
    while (!stop_) {
      ControlRequest r;
      while (s_.poll(r)) {
        {
          std::lock_guard<std::mutex> lk(mu_);
          seen_.push_back(r.command);
        }
        if (r.command == ControlCommand::Clear)
          s_.reply(r.id, false, "not aborted: nothing to clear");
        else
          s_.reply(r.id, true, control_command_name(r.command));
      }
      std::this_thread::sleep_for(1ms);  // the cycle's period
    }
  }
  ControlServer& s_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::vector<ControlCommand> seen_;
  std::thread t_;
};

int raw_connect(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path.c_str(), path.size());
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

std::string ask(const std::string& path, const std::string& line, int timeout_ms = 5000) {
  std::string reply;
  const auto r = send_control_command(path, line, reply, timeout_ms);
  EXPECT_EQ(r, ControlSendResult::Ok) << reply;
  return reply;
}

// Waits (bounded) for EOF from the server on fd.
bool closed_by_server(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return false;
  char c;
  return ::recv(fd, &c, 1, MSG_DONTWAIT) == 0;
}
}  // namespace

TEST(ControlServer, SocketIsOwnerAndGroupOnly) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  struct stat st {};
  ASSERT_EQ(::lstat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660U);
  s.stop();
  EXPECT_NE(::lstat(path.c_str(), &st), 0) << "stop removes the socket";
}

TEST(ControlServer, CommandsRoundTripWithTheCyclesVerdict) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  FakeCycle cycle(s);
  EXPECT_EQ(ask(path, "Start"), "ok Start");
  EXPECT_EQ(ask(path, "  hOLD \r"), "ok Hold") << "case-insensitive, blanks ignored";
  EXPECT_EQ(ask(path, "unsuspend"), "ok Unsuspend");
  EXPECT_EQ(ask(path, "Clear"), "refused not aborted: nothing to clear");
  for (const char* c : {"Reset", "Stop", "Unhold", "Suspend", "Abort"}) EXPECT_EQ(ask(path, c), std::string("ok ") + c);
  const auto seen = cycle.seen();
  ASSERT_EQ(seen.size(), 9U);
  EXPECT_EQ(seen[0], ControlCommand::Start);
  EXPECT_EQ(seen[1], ControlCommand::Hold);
  EXPECT_EQ(seen[3], ControlCommand::Clear);
  EXPECT_EQ(s.requests(), 9U);
}

TEST(ControlServer, UnknownCommandIsRefusedAndNeverReachesTheCycle) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  const std::string r = ask(path, "Jump");
  EXPECT_EQ(r.rfind("error unknown command", 0), 0U) << r;
  EXPECT_EQ(ask(path, std::string(300, 'x')).rfind("error request line too long", 0), 0U);
  EXPECT_EQ(ask(path, "Start now").rfind("error unknown command", 0), 0U);
  ControlRequest req;
  EXPECT_FALSE(s.poll(req));
  EXPECT_EQ(s.requests(), 0U);
}

TEST(ControlServer, NoVerdictInTimeAnswersPendingAndKeepsTheCommand) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  s.set_timeouts(150ms, 5000ms);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  const std::string r = ask(path, "Stop");
  EXPECT_EQ(r.rfind("pending Stop queued", 0), 0U) << r;
  ControlRequest req;
  ASSERT_TRUE(s.poll(req)) << "the command stays queued for the cycle";
  EXPECT_EQ(req.command, ControlCommand::Stop);
  EXPECT_NE(req.id, 0U);
  s.reply(req.id, true, "late");  // the client has gone: dropped, counted
  for (int i = 0; i < 2000 && s.dropped_replies() == 0; ++i) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(s.dropped_replies(), 1U);
}

TEST(ControlServer, SilentClientsDoNotBlockOthersAndAreDropped) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  s.set_timeouts(1000ms, 300ms);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  FakeCycle cycle(s);
  std::vector<int> silent;
  for (int i = 0; i < 3; ++i) {
    silent.push_back(raw_connect(path));
    ASSERT_GE(silent.back(), 0);
  }
  ::send(silent[0], "Sta", 3, MSG_NOSIGNAL);  // half a line, then nothing
  EXPECT_EQ(ask(path, "Start", 2000), "ok Start") << "others are served while three say nothing";
  for (int fd : silent) {
    EXPECT_TRUE(closed_by_server(fd, 3000)) << "a silent client is dropped after the idle timeout";
    ::close(fd);
  }
  for (int i = 0; i < 1000 && s.connected_clients() != 0; ++i) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(s.connected_clients(), 0);
  ASSERT_EQ(cycle.seen().size(), 1U) << "half a line is never a command";
}

TEST(ControlServer, ClientTableFullAnswersBusy) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  std::vector<int> fds;
  for (int i = 0; i < 8; ++i) fds.push_back(raw_connect(path));
  // The server has accepted the eight before the ninth arrives.
  for (int i = 0; i < 5000 && s.connected_clients() < 8; ++i) std::this_thread::sleep_for(1ms);
  ASSERT_EQ(s.connected_clients(), 8);
  std::string reply;
  ASSERT_EQ(send_control_command(path, "Start", reply, 3000), ControlSendResult::Ok);
  EXPECT_EQ(reply.rfind("busy too many clients", 0), 0U) << reply;
  for (int fd : fds) ::close(fd);
  ControlRequest req;
  EXPECT_FALSE(s.poll(req));
}

TEST(ControlServer, StatusRequestReturnsTheLatestSnapshot) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  StatusPublisher pub;
  ControlServer s(path, &pub);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  EXPECT_EQ(ask(path, "status"), "error no status published yet");
  StatusSnapshot snap;
  snap.set_state("Held");
  snap.carcass_id = 23;
  snap.add_alarm("PRESSURE_LOW");
  pub.publish(snap);
  const std::string j = ask(path, "STATUS");
  auto f = parse_status_json(j, "socket");
  ASSERT_TRUE(f.has_value()) << f.error().message << " in " << j;
  EXPECT_STREQ(f->snapshot.state, "Held");
  EXPECT_EQ(f->snapshot.carcass_id, 23U);
  EXPECT_STREQ(f->snapshot.alarms[0], "PRESSURE_LOW");
  EXPECT_EQ(f->meta.pid, static_cast<std::int64_t>(::getpid()));
}

TEST(ControlServer, StaleSocketIsReplacedLiveOneAndOtherFilesRefused) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  {  // a socket file left by a dead controller
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, path.c_str(), path.size());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ::close(fd);
  }
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  ControlServer second(path);
  EXPECT_FALSE(second.start(&err));
  EXPECT_NE(err.find("another controller is already listening"), std::string::npos) << err;
  s.stop();

  const std::string file = d.file("not-a-socket");
  std::ofstream(file) << "keep me";
  ControlServer third(file);
  EXPECT_FALSE(third.start(&err));
  EXPECT_NE(err.find("is not a socket"), std::string::npos) << err;
  EXPECT_TRUE(std::ifstream(file).good()) << "a regular file is never removed";
}

TEST(ControlServer, StopIsPromptWithAClientConnected) {
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  const int fd = raw_connect(path);
  ASSERT_GE(fd, 0);
  for (int i = 0; i < 5000 && s.connected_clients() < 1; ++i) std::this_thread::sleep_for(1ms);
  ASSERT_EQ(s.connected_clients(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  s.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  EXPECT_TRUE(closed_by_server(fd, 1000));
  ::close(fd);
  std::string reply;
  EXPECT_EQ(send_control_command(path, "Start", reply, 1000), ControlSendResult::NoController);
}

TEST(ControlServer, CycleSideIsAllocationFree) {
  if (!ovicut::test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  TempDir d;
  const std::string path = d.file("ctl.sock");
  ControlServer s(path);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  std::size_t allocs = 0;
  {
    ovicut::test::AllocScope scope;
    ControlRequest r;
    for (int i = 0; i < 10000; ++i) {
      s.poll(r);
      if (i % 100 == 0) s.reply(12345, true, "no such request");
    }
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0U);
}

TEST(ControlClient, NoServerIsNoController) {
  TempDir d;
  std::string reply;
  EXPECT_EQ(send_control_command(d.file("none.sock"), "Start", reply, 500), ControlSendResult::NoController);
  EXPECT_NE(reply.find("none.sock"), std::string::npos);
}
