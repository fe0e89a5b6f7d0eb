// The robot link's lifecycle (drivers/driver_error.hpp): constructing it does
// no bus I/O, configure() sets the receive filters and refuses what it cannot
// carry, and an unconfigured link stays silent.
#include <gtest/gtest.h>

#include <vector>

#include "drivers/robot_link/protocol.hpp"
#include "drivers/robot_link/robot_link.hpp"
#include "link_fixture.hpp"

namespace ovicut {
namespace {

// A bus that records what the link does to it.
struct RecordingBus final : hal::CanBus {
  bool accept_filters = true;
  int filter_calls = 0;
  std::vector<hal::CanFrame> sent;
  hal::SendResult send(const hal::CanFrame& f) override {
    sent.push_back(f);
    return hal::SendResult::Sent;
  }
  bool receive(hal::CanFrame&) override { return false; }
  [[nodiscard]] hal::BusState state() const override { return hal::BusState::ErrorActive; }
  [[nodiscard]] hal::CanCounters counters() const override { return {}; }
  bool set_filters(std::span<const hal::CanFilter>) override {
    ++filter_calls;
    return accept_filters;
  }
};

TEST(RobotLinkLifecycle, ConstructingTouchesNoBusAndStepsStaySilentUntilConfigured) {
  RecordingBus bus;
  test::TestGate gate;
  drivers::RobotLink link(test::link_config(), bus, gate);
  EXPECT_EQ(bus.filter_calls, 0) << "the constructor does no bus I/O";
  for (int i = 0; i < 50; ++i) link.step(hal::ms_to_ns(4 * i));
  EXPECT_TRUE(bus.sent.empty()) << "no heartbeat from an unconfigured link";
  EXPECT_FALSE(link.park());
  EXPECT_EQ(link.last_error(), drivers::LinkError::NotConnected);

  ASSERT_TRUE(link.configure().has_value());
  EXPECT_TRUE(link.configured());
  EXPECT_EQ(bus.filter_calls, 1);
  for (int i = 50; i < 100; ++i) link.step(hal::ms_to_ns(4 * i));
  EXPECT_FALSE(bus.sent.empty()) << "configured: the heartbeat goes out";
}

TEST(RobotLinkLifecycle, RefusesFiltersTheBusDoesNotTake) {
  RecordingBus bus;
  bus.accept_filters = false;
  test::TestGate gate;
  drivers::RobotLink link(test::link_config(), bus, gate);
  const auto r = link.configure();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, drivers::DriverErrorCode::Bus);
  EXPECT_NE(r.error().message().find("receive filters"), std::string_view::npos) << r.error().message();
  EXPECT_FALSE(link.configured());
}

TEST(RobotLinkLifecycle, RefusesAPathCapacityTheWireCannotIndex) {
  RecordingBus bus;
  test::TestGate gate;
  const auto too_many = static_cast<std::size_t>(drivers::link::kMaxWaypointsOnWire) + 1;
  drivers::RobotLink link(test::link_config(), bus, gate, too_many);
  const auto r = link.configure();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, drivers::DriverErrorCode::Capacity);
  EXPECT_NE(r.error().message().find("capacity.max_waypoints_per_cut"), std::string_view::npos) << r.error().message();
  // The largest the wire carries is accepted, never silently shortened.
  drivers::RobotLink largest(test::link_config(), bus, gate,
                             static_cast<std::size_t>(drivers::link::kMaxWaypointsOnWire));
  ASSERT_TRUE(largest.configure().has_value());
  EXPECT_EQ(largest.path_capacity(), static_cast<std::size_t>(drivers::link::kMaxWaypointsOnWire));
}

}  // namespace
}  // namespace ovicut
