// 100 HTTP clients on 127.0.0.1 for 10 s against the HMI of a simulated cell
// running in real time (the cell of `ovicut sim --hmi`: the HmiSession's
// status and commands on the cycle's thread, the server on its own): the
// control period and its jitter stay what they were without clients, and
// the cycle's thread (the cell's step and the session's part of it)
// allocates nothing.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "app/simulation/sim_cell.hpp"
#include "app/control/control_client.hpp"
#include "app/hmi/hmi_session.hpp"
#include "config/loader.hpp"

using namespace ovicut;
using Clock = std::chrono::steady_clock;

namespace {

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

// One request, the whole answer; "" when the connection failed.
std::string http(int port, const std::string& req, int timeout_ms = 5000) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::send(fd, req.data(), req.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(req.size())) {
    char buf[8192];
    const auto until = Clock::now() + std::chrono::milliseconds(timeout_ms);  // a live stream never ends by itself
    for (ssize_t n; Clock::now() < until && (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
      out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

struct Intervals {
  std::vector<double> ms;
  double p99() const {
    auto v = ms;
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() * 99 / 100];
  }
  double mean() const {
    double s = 0;
    for (double x : ms) s += x;
    return ms.empty() ? 0 : s / static_cast<double>(ms.size());
  }
};

}  // namespace

TEST(HmiLoad, HundredClientsForTenSecondsLeaveTheCycleAlone) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  auto cfg = config::load_embedded_sim();
  cfg.valve_terminal.response_timeout_ms = 1000;  // wall clock: a loaded CI machine must not lose the terminal
  const std::string dir = ::testing::TempDir() + "hmi_load_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const int port = free_port();
  std::string err;
  auto session = hmi::HmiSession::start_for_sim(cfg, "127.0.0.1:" + std::to_string(port), dir, &err);
  ASSERT_TRUE(session) << err;

  std::atomic<bool> stop{false};
  std::atomic<int> phase{0};  // 0 warm-up, 1 baseline, 2 under load, 3 done
  Intervals base, loaded;
  std::size_t cycle_allocs = 0;
  Clock::time_point last{};
  simulation::SimRunOptions o;
  o.carcasses = 1;
  o.realtime = true;
  // The terminal in process: the simulated cycle waits for no other thread
  // (with the Modbus TCP simulator it waits for its server thread each period,
  // which a loaded machine delays; the real controller's I/O thread does not).
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.external_operator = true;
  o.stop = &stop;
  o.progress = false;
  o.out_dir = dir;
  o.journal = dir + "/ovicut.journal";
  o.before_cycle = [] { test::AllocCounter::arm_this_thread(); };
  o.after_cycle = [] { test::AllocCounter::disarm_this_thread(); };
  o.on_step = [&](simulation::SimCell& sc) {
    test::AllocCounter::arm_this_thread();
    session->on_cycle(sc.cell(), sc.journal(), sc.now());
    test::AllocCounter::disarm_this_thread();
    const auto now = Clock::now();
    const int p = phase.load();
    if (last != Clock::time_point{} && (p == 1 || p == 2))
      (p == 1 ? base : loaded).ms.push_back(std::chrono::duration<double, std::milli>(now - last).count());
    last = now;
  };
  base.ms.reserve(20000);
  loaded.ms.reserve(20000);
  simulation::SimCell sim(cfg, o);
  // The cycle at a real-time priority, as the unit's CPUSchedulingPolicy=fifo
  // runs it (docs/services.md): on 2 shared cores 100 busy clients otherwise
  // take its CPU, HMI or not (measured: p99 period 5 -> 32 ms at normal priority).
  std::atomic<int> rt{-1};
  std::thread cycle([&] {
    sched_param sp{};
    sp.sched_priority = 10;
    rt = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    (void)sim.run();
  });
  // The cell runs a carcass meanwhile: Reset, then Start, as `ovicut ctl` would.
  std::string reply;
  const std::string sock = dir + "/ovicut.sock";
  ASSERT_EQ(app::send_control_command(sock, "Reset", reply, 3000), app::ControlSendResult::Ok);
  for (int i = 0; i < 100 && reply.rfind("ok", 0) != 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    (void)app::send_control_command(sock, "Start", reply, 3000);
  }
  EXPECT_EQ(reply.rfind("ok", 0), 0u) << reply;
  test::AllocCounter::reset();
  phase = 1;
  std::this_thread::sleep_for(std::chrono::seconds(3));
  phase = 2;
  std::atomic<bool> clients_stop{false};
  std::atomic<std::uint64_t> ok{0}, failed{0}, streams{0};
  std::vector<std::thread> clients;
  const std::string token_line = "Authorization: Bearer wrong-token-of-a-client\r\n";
  for (int k = 0; k < 100; ++k) {
    clients.emplace_back([&, k] {
      while (!clients_stop) {
        std::string r;
        if (k < 8) {  // live pages: held open for a second each
          r = http(port, "GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n", 1000);
          if (r.find("data: {") != std::string::npos) ++streams;
          continue;
        }
        if (k % 10 == 0)  // some try commands with a wrong token
          r = http(port, "POST /api/command HTTP/1.1\r\nHost: x\r\n" + token_line +
                             "Content-Length: 19\r\n\r\n{\"command\":\"Hold\"}\n");
        else
          r = http(port,
                   k % 3 == 0 ? "GET / HTTP/1.1\r\nHost: x\r\n\r\n" : "GET /api/status HTTP/1.1\r\nHost: x\r\n\r\n");
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // 10 requests a second each
        if (r.rfind("HTTP/1.1 200", 0) == 0 || r.rfind("HTTP/1.1 401", 0) == 0 || r.rfind("HTTP/1.1 429", 0) == 0)
          ++ok;
        else
          ++failed;
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(10));
  clients_stop = true;
  for (auto& t : clients) t.join();
  phase = 3;
  cycle_allocs = test::AllocCounter::allocations();
  stop = true;
  cycle.join();
  session->stop();

  const double period = cfg.timing.control_period_ms;
  std::printf("cycle without clients: %zu periods, mean %.3f ms, p99 %.3f ms\n", base.ms.size(), base.mean(),
              base.p99());
  std::printf(
      "cycle with 100 clients: %zu periods, mean %.3f ms, p99 %.3f ms; %llu answers, %llu failed, "
      "%llu live streams\n",
      loaded.ms.size(), loaded.mean(), loaded.p99(), static_cast<unsigned long long>(ok.load()),
      static_cast<unsigned long long>(failed.load()), static_cast<unsigned long long>(streams.load()));
  EXPECT_EQ(rt.load(), 0) << "the cycle thread could not get SCHED_FIFO (run as root, as CI does)";
  EXPECT_EQ(cycle_allocs, 0u) << "allocations on the cycle's thread";
  EXPECT_GT(ok.load(), 5000u);
  EXPECT_EQ(failed.load(), 0u);
  EXPECT_GT(streams.load(), 8u);
  EXPECT_GT(loaded.ms.size(), static_cast<std::size_t>(9000 / period));
  // The period stays the period; its jitter grows by less than 1 ms at p99
  // (the machine is shared: the baseline is measured on it, just before).
  EXPECT_NEAR(loaded.mean(), period, 0.05 * period);
  EXPECT_LT(loaded.p99(), std::max(base.p99(), period) + 1.0);
  std::filesystem::remove_all(dir);
}
