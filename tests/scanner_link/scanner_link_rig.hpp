#pragma once
// A scanner-bridge simulator on an ephemeral port and a ScannerLink on it,
// with short timeouts so that every fault resolves well within a second.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "drivers/scanner_link/scanner_link.hpp"
#include "hal/clock.hpp"
#include "sim/scanner_bridge/scanner_bridge_server.hpp"

namespace ovicut::test {

inline drivers::ScannerLinkOptions fast_options(std::uint16_t port, int timeout_ms = 400) {
  drivers::ScannerLinkOptions o;
  o.host = "127.0.0.1";
  o.port = port;
  o.timeout = hal::ms_to_ns(timeout_ms);
  o.reconnect_min = hal::ms_to_ns(10);
  o.reconnect_max = hal::ms_to_ns(80);
  return o;
}

inline const hal::Clock& wall_clock() {
  static const hal::SystemClock clock;
  return clock;
}

// A scanner link on the wall clock, configured (its I/O thread running).
struct ConfiguredLink : drivers::ScannerLink {
  explicit ConfiguredLink(const drivers::ScannerLinkOptions& o) : drivers::ScannerLink(o, wall_clock()) {
    EXPECT_TRUE(configure().has_value()) << "the scanner link does not configure";
  }
};

// Point i of a test cloud: distinct, exactly representable values.
inline cloud::Point test_point(std::size_t i) {
  const auto f = static_cast<float>(i);
  return {f * 0.25f - 100.0f, -f * 0.5f, 640.0f + f * 0.125f};
}

inline sim::ScannerBridgeServer::CloudSource cloud_of(std::size_t n) {
  return [n](std::uint32_t, std::vector<cloud::Point>& out) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(test_point(i));
  };
}

// Polls until the job is done; bounded.
inline hal::ScanState wait_done(hal::Scanner& s, int limit_ms = 3000) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(limit_ms);
  hal::ScanState st = s.poll();
  while (st == hal::ScanState::Busy && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    st = s.poll();
  }
  return st;
}

// One scan start to finish; acknowledged.
inline hal::ScanState scan_once(hal::Scanner& s, cloud::PointCloud& out, int limit_ms = 3000) {
  if (!s.trigger(out)) return hal::ScanState::Busy;
  const auto st = wait_done(s, limit_ms);
  if (st != hal::ScanState::Busy) s.acknowledge();
  return st;
}

}  // namespace ovicut::test
