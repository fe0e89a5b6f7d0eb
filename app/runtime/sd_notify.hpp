#pragma once
// sd_notify(3) by hand (no libsystemd): one datagram to $NOTIFY_SOCKET, a
// filesystem path or, with a leading '@', an abstract-namespace address.
// Used by `ovicut run` under the unit config/systemd/ovicut.service
// (Type=notify, WatchdogSec): READY=1 once the cell is up, WATCHDOG=1 while
// the control cycle runs, STOPPING=1 at shut-down.
//
// Each call makes a few system calls (socket, sendto, close): not for the
// control cycle. The cycle feeds the watchdog through WatchdogFeeder::kick().
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace ovicut::app {

enum class NotifyResult {
  Sent,
  NotConfigured,  // no $NOTIFY_SOCKET: not started by systemd (a normal case)
  Failed,         // unusable address, or the send failed
};

// Sends `state` (e.g. "READY=1\nSTATUS=running") as one datagram.
NotifyResult notify(const char* state);
NotifyResult notify_ready();
NotifyResult notify_watchdog();
NotifyResult notify_stopping();
NotifyResult notify_status(const char* text);  // "STATUS=" + text (truncated to 200 bytes)

// The watchdog period systemd expects (WATCHDOG_USEC), or 0 when absent,
// malformed, or meant for another process (WATCHDOG_PID set and not ours).
std::chrono::microseconds watchdog_period();

// WatchdogFeeder: the cycle calls kick() (one relaxed atomic increment, no
// system call) every period it runs; a thread sends WATCHDOG=1 every half
// watchdog period if and only if the cycle kicked since the last send. A
// stalled cycle stops the pings and systemd restarts the service. With a zero
// period start() does nothing.
class WatchdogFeeder {
 public:
  explicit WatchdogFeeder(std::chrono::microseconds period) : period_(period) {}
  ~WatchdogFeeder() { stop(); }
  WatchdogFeeder(const WatchdogFeeder&) = delete;
  WatchdogFeeder& operator=(const WatchdogFeeder&) = delete;

  void kick() { kicks_.fetch_add(1, std::memory_order_relaxed); }
  void start();
  void stop();  // prompt; idempotent
  [[nodiscard]] std::uint64_t pings() const { return pings_.load(std::memory_order_relaxed); }

 private:
  std::chrono::microseconds period_;
  std::atomic<std::uint64_t> kicks_{0};
  std::atomic<std::uint64_t> pings_{0};
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
};

}  // namespace ovicut::app
