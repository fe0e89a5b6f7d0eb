#pragma once
// ScannerBridgeServer: the scanner bridge's side of the scanner link
// (docs/scanner-link.md) as a real TCP server on 127.0.0.1 only, for the
// tests of drivers::ScannerLink. SCAN <seq> is answered with the cloud the cloud
// source gives, TARGET <seq> with the set target pose.
//
// - start(): binds 127.0.0.1:port (0: the kernel picks a free one, returned),
//   then serves one client at a time from its own thread (a new connection
//   replaces the old one). Returns errno on failure (e.g. EADDRINUSE).
// - stop(): wakes the thread (eventfd), joins it, closes every socket;
//   bounded by one reply's send (at most 2 s against a client that reads nothing).
// - inject(fault, n): the next n requests get the fault instead of a good
//   reply: no answer, a wrong seq, a bad magic, a truncated reply (half the
//   payload, then the connection closed), a cloud length not a multiple of 12,
//   an error reply, or the connection closed without a reply.
// - The cloud source and the target may be changed at any time (under a lock).
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "sim/net/loopback_listener.hpp"

namespace ovicut::sim {

enum class BridgeFault : std::uint8_t { None, NoAnswer, WrongSeq, BadMagic, Truncated, BadLength, ErrorReply, Close };

class ScannerBridgeServer {
 public:
  // Fills `out` with the cloud for request `seq` (points in {S}, mm).
  using CloudSource = std::function<void(std::uint32_t seq, std::vector<cloud::Point>& out)>;

  explicit ScannerBridgeServer(std::uint16_t port = 0);
  ~ScannerBridgeServer();
  ScannerBridgeServer(const ScannerBridgeServer&) = delete;
  ScannerBridgeServer& operator=(const ScannerBridgeServer&) = delete;

  Expected<std::uint16_t, int> start();
  void stop();
  [[nodiscard]] std::uint16_t port() const { return port_; }

  void set_cloud_source(CloudSource source);
  void set_target(const Pose& target);
  void set_error_text(std::string text);
  void inject(BridgeFault fault, int times = 1);

  [[nodiscard]] std::uint64_t requests() const { return requests_.load(); }
  [[nodiscard]] std::uint64_t accepted() const { return accepted_.load(); }

 private:
  void run();
  void close_client();
  void serve_line(const std::string& line);
  bool send_all(const std::vector<char>& bytes);

  std::uint16_t port_;
  LoopbackListener listener_;
  int client_fd_ = -1;
  std::string line_;  // server thread
  std::mutex mu_;
  CloudSource source_;
  Pose target_;
  std::string error_text_ = "scanner bridge: simulated error";
  BridgeFault fault_ = BridgeFault::None;
  int fault_times_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> requests_{0}, accepted_{0};
  std::thread thread_;
};

}  // namespace ovicut::sim
