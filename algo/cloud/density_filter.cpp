#include "algo/cloud/density_filter.hpp"

namespace ovicut::cloud {

void DensityFilter::reserve(std::size_t max_points, float cell_mm) {
  cells_.reserve(max_points, cell_mm);
  if (nsum_.size() != cells_.slot_count()) nsum_.assign(cells_.slot_count(), VoxelGrid::kNone);
}

std::size_t DensityFilter::filter(std::span<const Point> in, int min_neighbours, PointCloud& out) {
  for (std::size_t i = 0; i < cells_.size(); ++i) nsum_[cells_.used_slot(i)] = VoxelGrid::kNone;
  cells_.clear();
  out.clear();
  for (const Point& p : in) cells_.insert(p);
  std::size_t removed = 0;
  const auto need = static_cast<std::uint32_t>(min_neighbours < 1 ? 1 : min_neighbours);
  for (const Point& p : in) {
    const VoxelGrid::Cell c = cells_.cell_of(p);
    const std::uint32_t s = cells_.find(c);
    if (s == VoxelGrid::kNone) {  // did not fit in the grid: no evidence, drop
      ++removed;
      continue;
    }
    std::uint32_t& sum = nsum_[s];
    if (sum == VoxelGrid::kNone) {
      sum = 0;
      for (std::uint32_t dz = 0; dz < 3; ++dz)
        for (std::uint32_t dy = 0; dy < 3; ++dy)
          for (std::uint32_t dx = 0; dx < 3; ++dx) {
            const std::uint32_t t = cells_.find({c.x + dx - 1, c.y + dy - 1, c.z + dz - 1});
            if (t != VoxelGrid::kNone) sum += cells_.count_at(t);
          }
    }
    if (sum >= need && out.push_back(p)) continue;
    ++removed;
  }
  return removed;
}

}  // namespace ovicut::cloud
