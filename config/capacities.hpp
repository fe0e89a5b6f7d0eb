#pragma once
// What every layer reserves for one carcass, derived from [capacity] in one
// place: the planner, the plan worker, the robot links and the robot
// simulators all size their buffers with these, so they cannot disagree.
// A path or transit that does not fit is refused by name (PATH_TOO_LONG),
// never cut short.
#include <algorithm>
#include <cstddef>

#include "algo/plan/transit.hpp"
#include "config/cell_config.hpp"

namespace ovicut::config {

// A cut's path as downloaded: the approach, the waypoints, the retract.
constexpr std::size_t cut_path_points(const CapacityConfig& c) {
  return static_cast<std::size_t>(c.max_waypoints_per_cut) + 2;
}

// A transit as downloaded: the via-points, then the cut's approach.
constexpr std::size_t transit_points() { return plan::kMaxTransitVias + 1; }

// One download to a robot: the longer of the two.
constexpr std::size_t robot_path_points(const CapacityConfig& c) {
  return std::max(cut_path_points(c), transit_points());
}

// The scanning robot's link: it moves to its stored scan poses by index and
// downloads no path; a few points are reserved for the protocol's sake.
inline constexpr std::size_t kScanLinkPathPoints = 4;

}  // namespace ovicut::config
