// drivers::ScannerLink against the scanner-bridge simulator on 127.0.0.1: round
// trips, capacity, timeout, protocol faults and reconnection.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstring>

#include "scanner_link_rig.hpp"

using namespace ovicut;
using drivers::ScanError;
using hal::ScanState;
using test::cloud_of;
using test::ConfiguredLink;
using test::fast_options;
using test::scan_once;
using test::test_point;
using test::wait_done;

namespace {

class ScannerLink : public ::testing::Test {
 protected:
  void SetUp() override {
    auto p = server.start();
    ASSERT_TRUE(p) << "cannot start the bridge simulator: " << std::strerror(p.error());
    server.set_cloud_source(cloud_of(1000));
    scanner = std::make_unique<ConfiguredLink>(fast_options(*p));
  }

  void expect_cloud(const cloud::PointCloud& c, std::size_t n) {
    ASSERT_EQ(c.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(c[i], test_point(i)) << "point " << i;
  }

  sim::ScannerBridgeServer server;
  std::unique_ptr<drivers::ScannerLink> scanner;
  cloud::PointCloud cloud{5000};
};

TEST_F(ScannerLink, CloudRoundTripPointForPoint) {
  ASSERT_TRUE(scanner->trigger(cloud));
  EXPECT_FALSE(scanner->trigger(cloud)) << "busy";
  EXPECT_FALSE(scanner->trigger_target()) << "busy";
  ASSERT_EQ(wait_done(*scanner), ScanState::Ready) << drivers::to_string(scanner->last_error());
  expect_cloud(cloud, 1000);
  EXPECT_EQ(cloud.capacity(), 5000u);
  scanner->acknowledge();
  EXPECT_EQ(scanner->poll(), ScanState::Idle);
  // A second scan on the same connection; an empty cloud is a good cloud.
  server.set_cloud_source(cloud_of(0));
  EXPECT_EQ(scan_once(*scanner, cloud), ScanState::Ready);
  EXPECT_TRUE(cloud.empty());
  EXPECT_EQ(scanner->connects(), 1u);
  EXPECT_EQ(server.requests(), 2u);
}

TEST_F(ScannerLink, LargeCloudRoundTrip) {
  cloud::PointCloud big(300000);
  server.set_cloud_source(cloud_of(300000));
  EXPECT_EQ(scan_once(*scanner, big), ScanState::Ready) << drivers::to_string(scanner->last_error());
  expect_cloud(big, 300000);
}

TEST_F(ScannerLink, TargetPoseRoundTrip) {
  Pose B;
  B.R = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  B.t = Vec3(12.5, -40.25, 655.125);
  server.set_target(B);
  ASSERT_TRUE(scanner->trigger_target());
  ASSERT_EQ(wait_done(*scanner), ScanState::Ready) << drivers::to_string(scanner->last_error());
  EXPECT_EQ(scanner->target().R, B.R);  // float64 on the wire: bit for bit
  EXPECT_EQ(scanner->target().t, B.t);
  scanner->acknowledge();
}

TEST_F(ScannerLink, TargetNotRigidFails) {
  Pose B;
  B.R = 2.0 * Mat3::Identity();
  server.set_target(B);
  ASSERT_TRUE(scanner->trigger_target());
  EXPECT_EQ(wait_done(*scanner), ScanState::Failed);
  EXPECT_EQ(scanner->last_error(), ScanError::BadPose);
}

TEST_F(ScannerLink, CapacityExceededFailsAndNextScanWorks) {
  cloud::PointCloud small(100);
  server.set_cloud_source(cloud_of(250));
  EXPECT_EQ(scan_once(*scanner, small), ScanState::Failed);
  EXPECT_EQ(scanner->last_error(), ScanError::Capacity);
  EXPECT_EQ(small.capacity(), 100u);
  expect_cloud(small, 100);  // cut at the capacity
  server.set_cloud_source(cloud_of(100));
  EXPECT_EQ(scan_once(*scanner, small), ScanState::Ready);
  expect_cloud(small, 100);
  EXPECT_EQ(scanner->connects(), 1u) << "the rest was read and discarded: the stream stayed in step";
}

TEST_F(ScannerLink, TimeoutFailsThenWorks) {
  server.inject(sim::BridgeFault::NoAnswer);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(scan_once(*scanner, cloud), ScanState::Failed);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(scanner->last_error(), ScanError::Timeout);
  EXPECT_GE(ms, 350);
  EXPECT_LT(ms, 1500);
  EXPECT_EQ(scan_once(*scanner, cloud), ScanState::Ready) << drivers::to_string(scanner->last_error());
  expect_cloud(cloud, 1000);
  EXPECT_GE(scanner->connects(), 2u) << "the connection is reset after a timeout";
}

TEST_F(ScannerLink, ErrorReplyFailsWithTextAndKeepsConnection) {
  server.set_error_text("projector over temperature");
  server.inject(sim::BridgeFault::ErrorReply);
  EXPECT_EQ(wait_done(*scanner, 0), ScanState::Idle);
  ASSERT_TRUE(scanner->trigger(cloud));
  EXPECT_EQ(wait_done(*scanner), ScanState::Failed);
  EXPECT_EQ(scanner->last_error(), ScanError::Bridge);
  EXPECT_STREQ(scanner->bridge_error(), "projector over temperature");
  scanner->acknowledge();
  EXPECT_EQ(scan_once(*scanner, cloud), ScanState::Ready);
  EXPECT_EQ(scanner->connects(), 1u);
}

struct FaultCase {
  const char* name;
  sim::BridgeFault fault;
  ScanError error;
  bool target;
};

class ScannerLinkFault : public ScannerLink, public ::testing::WithParamInterface<FaultCase> {};

TEST_P(ScannerLinkFault, FailsThenReconnectsAndWorks) {
  const FaultCase& c = GetParam();
  server.inject(c.fault);
  if (c.target) {
    ASSERT_TRUE(scanner->trigger_target());
  } else {
    ASSERT_TRUE(scanner->trigger(cloud));
  }
  EXPECT_EQ(wait_done(*scanner), ScanState::Failed);
  EXPECT_EQ(scanner->last_error(), c.error) << drivers::to_string(scanner->last_error());
  scanner->acknowledge();
  EXPECT_EQ(scan_once(*scanner, cloud), ScanState::Ready) << drivers::to_string(scanner->last_error());
  expect_cloud(cloud, 1000);
  EXPECT_EQ(scanner->connects(), 2u);
  EXPECT_GE(scanner->resets(), 1u);
}

std::string fault_name(const ::testing::TestParamInfo<FaultCase>& p) { return p.param.name; }

INSTANTIATE_TEST_SUITE_P(
    Faults, ScannerLinkFault,
    ::testing::Values(FaultCase{"wrong_seq", sim::BridgeFault::WrongSeq, ScanError::Protocol, false},
                      FaultCase{"bad_magic", sim::BridgeFault::BadMagic, ScanError::Protocol, false},
                      FaultCase{"bad_length", sim::BridgeFault::BadLength, ScanError::Protocol, false},
                      FaultCase{"truncated", sim::BridgeFault::Truncated, ScanError::Disconnected, false},
                      FaultCase{"closed", sim::BridgeFault::Close, ScanError::Disconnected, false},
                      FaultCase{"target_wrong_seq", sim::BridgeFault::WrongSeq, ScanError::Protocol, true},
                      FaultCase{"target_truncated", sim::BridgeFault::Truncated, ScanError::Disconnected, true}),
    fault_name);

// A port nobody listens on: bind an ephemeral one and close it again.
std::uint16_t free_port() {
  sim::ScannerBridgeServer probe;
  auto p = probe.start();
  return p ? *p : 0;
}

TEST(ScannerLinkReconnect, BridgeAbsentThenStarted) {
  const std::uint16_t port = free_port();
  ASSERT_NE(port, 0);
  ConfiguredLink scanner(fast_options(port, 200));
  cloud::PointCloud cloud(2000);
  EXPECT_EQ(scan_once(scanner, cloud), ScanState::Failed);
  EXPECT_EQ(scanner.last_error(), ScanError::Disconnected);
  EXPECT_FALSE(scanner.connected());

  sim::ScannerBridgeServer server(port);
  auto p = server.start();
  ASSERT_TRUE(p) << std::strerror(p.error());
  server.set_cloud_source(cloud_of(1500));
  // Within the back-off (<= 80 ms here) the link is back; the scan waits for it.
  EXPECT_EQ(scan_once(scanner, cloud), ScanState::Ready) << drivers::to_string(scanner.last_error());
  ASSERT_EQ(cloud.size(), 1500u);
  EXPECT_EQ(cloud[1499], test_point(1499));
  EXPECT_EQ(scanner.connects(), 1u);
}

TEST(ScannerLinkReconnect, BridgeRestartsBetweenScans) {
  auto server = std::make_unique<sim::ScannerBridgeServer>();
  auto p = server->start();
  ASSERT_TRUE(p);
  const std::uint16_t port = *p;
  server->set_cloud_source(cloud_of(10));
  ConfiguredLink scanner(fast_options(port));
  cloud::PointCloud cloud(100);
  EXPECT_EQ(scan_once(scanner, cloud), ScanState::Ready);
  server.reset();  // the bridge goes away
  for (int i = 0; i < 200 && scanner.connected(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(scanner.connected()) << "the closed connection is noticed while idle";
  server = std::make_unique<sim::ScannerBridgeServer>(port);
  ASSERT_TRUE(server->start());
  server->set_cloud_source(cloud_of(20));
  EXPECT_EQ(scan_once(scanner, cloud), ScanState::Ready) << drivers::to_string(scanner.last_error());
  EXPECT_EQ(cloud.size(), 20u);
  EXPECT_EQ(scanner.connects(), 2u);
}

TEST(ScannerLinkReconnect, DestructorIsPromptWhileWaiting) {
  const std::uint16_t port = free_port();
  const auto t0 = std::chrono::steady_clock::now();
  {
    ConfiguredLink scanner(fast_options(port, 5000));
    cloud::PointCloud cloud(10);
    ASSERT_TRUE(scanner.trigger(cloud));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1000));
}

TEST(ScannerLinkLifecycle, UnconfiguredRefusesTriggersAndBadTimingsAreRefused) {
  const std::uint16_t port = free_port();
  drivers::ScannerLink idle(fast_options(port), test::wall_clock());  // constructing does no I/O
  cloud::PointCloud cloud(10);
  EXPECT_FALSE(idle.trigger(cloud)) << "no I/O thread before configure()";
  EXPECT_FALSE(idle.trigger_target());
  EXPECT_EQ(idle.poll(), ScanState::Idle);

  auto bad = fast_options(port);
  bad.reconnect_max = bad.reconnect_min / 2;
  drivers::ScannerLink wrong(bad, test::wall_clock());
  const auto r = wrong.configure();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, drivers::DriverErrorCode::BadSetting);
  EXPECT_NE(r.error().message().find("trigger_timeout_ms"), std::string_view::npos) << r.error().message();
  EXPECT_FALSE(wrong.trigger(cloud));
}

}  // namespace
