#include "algo/cloud/density_filter.hpp"

#include <algorithm>

namespace ovicut::cloud {

void DensityFilter::reserve(std::size_t max_points, float cell_mm) {
  cells_.reserve(max_points, cell_mm);
  cell_of_point_.reserve(max_points);
  nsum_.reserve(max_points);
  kept_.reserve(max_points);
}

std::size_t DensityFilter::filter(std::span<const Point> in, int min_neighbours, PointCloud& out) {
  cells_.clear();
  out.clear();
  // Counting pass; a point beyond the reserved capacity gets no cell (dropped).
  cell_of_point_.clear();
  const std::size_t n = std::min(in.size(), cell_of_point_.capacity());
  for (std::size_t i = 0; i < n; ++i) cell_of_point_.push_back(cells_.insert_index(in[i]));
  // The 27-cell sums, once per occupied cell.
  nsum_.clear();
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    const VoxelGrid::Cell k = cells_.cell_at(static_cast<std::uint32_t>(c));
    std::uint32_t sum = 0;
    for (std::uint32_t dz = 0; dz < 3; ++dz)
      for (std::uint32_t dy = 0; dy < 3; ++dy)
        for (std::uint32_t dx = 0; dx < 3; ++dx) {
          const std::uint32_t t = cells_.find({k.x + dx - 1, k.y + dy - 1, k.z + dz - 1});
          if (t != VoxelGrid::kNone) sum += cells_.count_at(t);
        }
    nsum_.push_back(sum);
  }
  const auto need = static_cast<std::uint32_t>(min_neighbours < 1 ? 1 : min_neighbours);
  std::size_t removed = in.size() - n;
  kept_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cell_of_point_[i];
    if (c == VoxelGrid::kNone) {  // did not fit in the grid: no evidence, drop
      ++removed;
      continue;
    }
    if (nsum_[c] >= need && out.push_back(in[i])) {
      kept_[i] = 1;
      continue;
    }
    ++removed;
  }
  return removed;
}

}  // namespace ovicut::cloud
