#pragma once
// The key of a square cell in a horizontal grid, for sorting points into
// cells: each axis's cell index biased by 2^20 into 21 bits (coordinates of
// +-2^20 cells, kilometres at the planner's millimetre cells), x above y, so
// the bits above 42 are free for a further key (a slice).
#include <cmath>
#include <cstdint>

namespace ovicut::plan {

inline std::uint64_t cell_index(double v, double inv_cell) {
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv_cell)) + (1 << 20)) & 0x1FFFFF;
}

inline std::uint64_t cell_key_xy(double x, double y, double inv_cell) {
  return (cell_index(x, inv_cell) << 21) | cell_index(y, inv_cell);
}

}  // namespace ovicut::plan
