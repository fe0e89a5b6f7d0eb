// A cut that does not fit its reserved download is refused by name
// (PATH_TOO_LONG), never shortened; one that fits exactly is accepted.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "app/planning/path_fit.hpp"
#include "config/capacities.hpp"

namespace ovicut {
namespace {

plan::Cut cut_with(int id, std::size_t waypoints, std::size_t vias) {
  plan::Cut c;
  c.id = id;
  c.waypoints.resize(waypoints);
  c.via.resize(vias);
  return c;
}

TEST(PathFit, ACutThatFitsExactlyIsAccepted) {
  const config::CapacityConfig cap;
  const std::size_t path_cap = config::cut_path_points(cap), transit_cap = config::transit_points();
  std::array<char, 128> err{};
  const auto c = cut_with(3, static_cast<std::size_t>(cap.max_waypoints_per_cut), transit_cap - 1);
  EXPECT_EQ(app::cut_path_points(c), path_cap);
  EXPECT_EQ(app::cut_transit_points(c), transit_cap);
  EXPECT_TRUE(app::cut_fits(c, path_cap, transit_cap, err));
}

TEST(PathFit, OneWaypointTooManyIsRefusedByName) {
  const config::CapacityConfig cap;
  const std::size_t path_cap = config::cut_path_points(cap), transit_cap = config::transit_points();
  std::array<char, 128> err{};
  const auto c = cut_with(5, static_cast<std::size_t>(cap.max_waypoints_per_cut) + 1, 2);
  ASSERT_FALSE(app::cut_fits(c, path_cap, transit_cap, err));
  EXPECT_EQ(std::string(err.data()), "cut 5: PATH_TOO_LONG: path of " + std::to_string(path_cap + 1) +
                                         " points exceeds the capacity of " + std::to_string(path_cap));
}

TEST(PathFit, ATransitWithTooManyViasIsRefusedByName) {
  const config::CapacityConfig cap;
  const std::size_t path_cap = config::cut_path_points(cap), transit_cap = config::transit_points();
  std::array<char, 128> err{};
  const auto c = cut_with(7, 10, transit_cap);
  ASSERT_FALSE(app::cut_fits(c, path_cap, transit_cap, err));
  EXPECT_EQ(std::string(err.data()), "cut 7: PATH_TOO_LONG: transit of " + std::to_string(transit_cap + 1) +
                                         " points exceeds the capacity of " + std::to_string(transit_cap));
}

TEST(PathFit, AShortErrorBufferIsCutNotOverrun) {
  std::array<char, 12> err{};
  err.fill('x');
  ASSERT_FALSE(app::cut_fits(cut_with(1, 50, 0), 10, 9, err));
  EXPECT_EQ(std::string(err.data()), "cut 1: PATH");  // 11 characters and the NUL
}

}  // namespace
}  // namespace ovicut
