#pragma once
// PointBuckets: exact nearest-neighbour queries over a span of points (the
// points must outlive it) by a uniform grid of cubic cells, in memory
// reserved once. build() is a counting sort of the point indices by cell:
// two linear passes, against the O(n log n) of a k-d tree with its node
// allocations, which cost more than all the queries of a cut-2 band (a few
// hundred queries over up to 400,000 points).
//
// A query visits the cells in rings of growing Chebyshev distance from its
// own cell and stops when no unvisited cell can hold a closer point: a point
// in a cell r rings out is at least (r - 1) cells away. Results are sorted by
// squared distance, computed as ((dx^2 + dy^2) + dz^2) in float, ties by
// point index; they do not depend on the cell size, which only sets the cost.
// The cell edge is the one asked for, or larger when the bounding box would
// need more cells than reserved.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "algo/cloud/huge_alloc.hpp"
#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

class PointBuckets {
 public:
  // For up to max_points points in up to max_cells cells.
  void reserve(std::size_t max_points, std::size_t max_cells);
  // Indexes pts (at most max_points of them: false, and empty, if more).
  bool build(std::span<const Point> pts, float cell_mm);
  [[nodiscard]] bool empty() const { return pts_.empty(); }
  [[nodiscard]] float cell_mm() const { return cell_; }
  // The k nearest points to q (k <= capacity of idx and d2, at most 256):
  // indices into the built span and squared distances, nearest first.
  // Returns how many were found: min(k, 256, number of points), 0 for a
  // non-finite q.
  std::size_t knn(const Point& q, std::size_t k, std::uint32_t* idx, float* d2) const;
  // Index of the nearest point (the index must not be empty, q finite).
  [[nodiscard]] std::uint32_t nearest(const Point& q) const {
    std::uint32_t i = 0;
    float d = 0;
    knn(q, 1, &i, &d);
    return i;
  }
  [[nodiscard]] const Point& point(std::uint32_t i) const { return pts_[i]; }

 private:
  template <typename T>
  using Array = std::vector<T, HugePageAllocator<T>>;
  std::span<const Point> pts_;
  Array<std::uint32_t> start_;  // per cell + 1: first entry of order_ (x fastest, then y, then z)
  Array<std::uint32_t> order_;  // point indices, by cell, ascending within a cell
  Array<std::uint32_t> cell_of_;
  std::size_t max_points_ = 0, max_cells_ = 0;
  Point lo_ = Point::Zero();
  float cell_ = 1.f, inv_ = 1.f;
  int nx_ = 0, ny_ = 0, nz_ = 0;
};

}  // namespace ovicut::cloud
