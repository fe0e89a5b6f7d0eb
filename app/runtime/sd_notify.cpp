#include "app/runtime/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

namespace ovicut::app {

NotifyResult notify(const char* state) {
  const char* env = std::getenv("NOTIFY_SOCKET");
  if (env == nullptr || env[0] == '\0') return NotifyResult::NotConfigured;
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  const std::size_t len = std::strlen(env);
  if ((env[0] != '/' && env[0] != '@') || len >= sizeof a.sun_path) return NotifyResult::Failed;
  std::memcpy(a.sun_path, env, len);
  if (env[0] == '@') a.sun_path[0] = '\0';  // abstract namespace: no trailing NUL counted
  const auto alen = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len + (env[0] == '/' ? 1 : 0));
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return NotifyResult::Failed;
  const std::size_t n = std::strlen(state);
  const ssize_t sent = ::sendto(fd, state, n, MSG_NOSIGNAL, reinterpret_cast<sockaddr*>(&a), alen);
  ::close(fd);
  return sent == static_cast<ssize_t>(n) ? NotifyResult::Sent : NotifyResult::Failed;
}

NotifyResult notify_ready() { return notify("READY=1"); }
NotifyResult notify_watchdog() { return notify("WATCHDOG=1"); }
NotifyResult notify_stopping() { return notify("STOPPING=1"); }

NotifyResult notify_status(const char* text) {
  char b[216] = "STATUS=";
  std::strncat(b, text ? text : "", 200);
  return notify(b);
}

std::chrono::microseconds watchdog_period() {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr || usec[0] == '\0') return std::chrono::microseconds(0);
  char* end = nullptr;
  const unsigned long long v = std::strtoull(usec, &end, 10);
  if (end == usec || *end != '\0' || v == 0) return std::chrono::microseconds(0);
  const char* pid = std::getenv("WATCHDOG_PID");
  if (pid != nullptr && pid[0] != '\0') {
    char* pe = nullptr;
    const long long p = std::strtoll(pid, &pe, 10);
    if (pe == pid || *pe != '\0' || p != static_cast<long long>(::getpid())) return std::chrono::microseconds(0);
  }
  return std::chrono::microseconds(static_cast<std::chrono::microseconds::rep>(v));
}

void WatchdogFeeder::start() {
  if (period_.count() <= 0 || thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = false;
  }
  thread_ = std::thread([this] {
    std::uint64_t seen = kicks_.load(std::memory_order_relaxed);
    std::unique_lock<std::mutex> lk(mu_);
    while (!cv_.wait_for(lk, period_ / 2, [this] { return stop_; })) {
      const std::uint64_t k = kicks_.load(std::memory_order_relaxed);
      if (k != seen) {
        seen = k;
        if (notify_watchdog() == NotifyResult::Sent) pings_.fetch_add(1, std::memory_order_relaxed);
      }
    }
  });
}

void WatchdogFeeder::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

}  // namespace ovicut::app
