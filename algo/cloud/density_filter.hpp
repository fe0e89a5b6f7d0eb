#pragma once
// Outlier removal on a voxelised cloud, a grid equivalent of the statistical
// outlier filter (k nearest neighbours) that runs in linear time.
//
// Every point is counted in a coarse cell of `cell_mm` (default: twice the
// voxel). A point is kept when the 3x3x3 coarse cells around its own hold at
// least `min_neighbours` points (itself included): about a 3-cell cube
// (12 mm for 2 mm voxels). A surface sampled every voxel puts ~36 points in
// that cube (~18 at an edge, ~9 at a corner); a stray floating in front of
// the surface, or an isolated speck of a few points, puts a handful. With
// min_neighbours = k this is "at least k neighbours within ~1.5 cells", the
// radius form of the k-nearest-neighbour test, at one hash lookup per point
// (the 27-cell sums are computed once per coarse cell, not per point, and
// each point remembers its cell's index from the counting pass).
//
// A speck larger than the neighbourhood (a lump of tissue, a fixture) is not
// an outlier by this test; fixtures are cropped first (crop.hpp).
#include <cstddef>
#include <span>
#include <vector>

#include "algo/cloud/huge_alloc.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "algo/cloud/voxel_grid.hpp"

namespace ovicut::cloud {

struct DensityFilterParams {
  float cell_mm = 4.0f;
  int min_neighbours = 16;
};

class DensityFilter {
 public:
  // Reserves for clouds of up to max_points points.
  void reserve(std::size_t max_points, float cell_mm);
  // Writes the kept points of `in` to `out` (cleared first; as many as fit).
  // Returns the number removed.
  std::size_t filter(std::span<const Point> in, int min_neighbours, PointCloud& out);
  // Per point of the last filter()'s input: 1 kept, 0 removed.
  [[nodiscard]] std::span<const std::uint8_t> kept() const { return kept_; }

 private:
  // In 2 MB pages (huge_alloc.hpp): fewer first-touch page faults.
  template <typename T>
  using Array = std::vector<T, HugePageAllocator<T>>;
  VoxelGrid cells_;
  Array<std::uint32_t> cell_of_point_;  // per input point: its cell's index in cells_, or kNone
  Array<std::uint32_t> nsum_;           // per cell of cells_: the 27-cell sum
  Array<std::uint8_t> kept_;            // per input point
};

}  // namespace ovicut::cloud
