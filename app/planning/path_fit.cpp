#include "app/planning/path_fit.hpp"

#include <cstdio>

namespace ovicut::app {

std::size_t cut_path_points(const plan::Cut& c) { return c.waypoints.size() + 2; }
std::size_t cut_transit_points(const plan::Cut& c) { return c.via.size() + 1; }

bool cut_fits(const plan::Cut& c, std::size_t path_capacity, std::size_t transit_capacity, std::span<char> error) {
  const bool transit = cut_transit_points(c) > transit_capacity;
  const bool path = cut_path_points(c) > path_capacity;
  if (!transit && !path) return true;
  if (!error.empty())
    std::snprintf(error.data(), error.size(), "cut %d: PATH_TOO_LONG: %s of %zu points exceeds the capacity of %zu",
                  c.id, transit ? "transit" : "path", transit ? cut_transit_points(c) : cut_path_points(c),
                  transit ? transit_capacity : path_capacity);
  return false;
}

}  // namespace ovicut::app
