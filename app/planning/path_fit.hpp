#pragma once
// Does a planned cut fit the downloads reserved for it (config/capacities.hpp)?
// A cut's path is the approach, its waypoints and the retract; its transit the
// via-points and the approach. One that does not fit is refused by name,
// "cut N: PATH_TOO_LONG: ...", and never shortened: a shortened cut would stop
// inside the carcass.
#include <cstddef>
#include <span>

#include "algo/plan/plan_types.hpp"

namespace ovicut::app {

// Points of the cut's downloaded path and transit.
[[nodiscard]] std::size_t cut_path_points(const plan::Cut& c);
[[nodiscard]] std::size_t cut_transit_points(const plan::Cut& c);

// True when both fit; else false with the reason in `error` (NUL-terminated,
// cut at its size). No allocation.
[[nodiscard]] bool cut_fits(const plan::Cut& c, std::size_t path_capacity, std::size_t transit_capacity,
                            std::span<char> error);

}  // namespace ovicut::app
