#pragma once
// The surface area each point of a voxel-downsampled cloud stands for, so
// that sums over the cloud are integrals over the surface, each patch
// counted once (cutting-scheme.md: the centre line is the area-weighted
// centroid of the visible surface).
//
// A voxel grid already counts a patch once however many scans saw it, but
// not by its area: a plane of area A with unit normal n crosses on average
// A (|nx| + |ny| + |nz|) / h^2 voxels of edge h, so a flank at 45 deg to the
// grid counts 1.41x, a patch facing an axis 1x; and where the scans sample
// the surface sparsely (grazing flanks) voxels are missed altogether. So the
// area is taken per coarse cell (cell_mm, 8 mm): a plane crossing a cube of
// edge H has on average the area H^2 / L1(n) inside it, with n the plane
// fitted (covariance, smallest eigenvector) to the cell's voxel centroids;
// the cell's points share that area equally, however many there are. A
// cell too sparse (< 6 points) or too round for a plane gets the mean over
// orientations, H^2 / 1.5.
//
// One grid of cells is not invariant to moving the cloud: where a cell
// boundary falls decides which points share a clipped cell's area, and
// along a long straight edge of the visible surface (a flank's end) every
// cell is clipped alike, so the centre line moved by 1-2 mm when the cloud
// was moved (measured, docs/planning.md). So kOffsets grids are built, offset
// by half a cell along two axes each (the face centres of the cell), and a
// point's weight is the mean of its weights in them: the same defined
// quantity, an area, with the grid's placement averaged out.
//
// Memory is reserved once (reserve); build() allocates nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

class AreaWeights {
 public:
  // Up to max_cells coarse cells (points falling into further cells get the
  // mean weight).
  static constexpr int kOffsets = 4;
  // Up to max_cells cells per grid, clouds of up to max_points points.
  void reserve(std::size_t max_cells, float voxel_mm, float cell_mm, std::size_t max_points);
  // Only the points with z in [z_lo, z_hi] are counted (give a margin of a
  // cell around the heights whose weights are needed: a cell cut by the
  // range would share its area among too few points).
  void build(std::span<const Point> pts, float z_lo = -1e30f, float z_hi = 1e30f);
  // Area in mm^2 that point i of the built cloud stands for (the mean
  // weight outside [z_lo, z_hi] or beyond max_points).
  [[nodiscard]] float weight_at(std::size_t i) const { return i < w_.size() ? w_[i] : mean_weight(); }
  // The same for a point given by position (a hash lookup per grid).
  [[nodiscard]] float weight(const Point& p) const;
  [[nodiscard]] float mean_weight() const { return voxel_ * voxel_ / 1.5f; }

 private:
  struct Cell {
    std::uint64_t key = 0;
    Eigen::Vector3f o = Eigen::Vector3f::Zero();  // first point: sums are relative to it
    Eigen::Vector3f s = Eigen::Vector3f::Zero();
    Eigen::Matrix<float, 6, 1> ss = Eigen::Matrix<float, 6, 1>::Zero();
    std::uint32_t n = 0;
    float w = 0;
  };
  struct Grid {
    Eigen::Vector3f offset = Eigen::Vector3f::Zero();  // in cells
    std::vector<Cell> cells;
    std::vector<std::uint32_t> table;  // cell index + 1; 0 = empty; size a power of two
  };
  [[nodiscard]] std::uint64_t key_of(const Grid& g, const Point& p) const;
  [[nodiscard]] static std::uint32_t find(const Grid& g, std::uint64_t key);  // index + 1, or 0
  std::uint32_t find_or_add(Grid& g, std::uint64_t key, const Point& p) const;
  void build_grid(Grid& g, std::span<const Point> pts);

  float voxel_ = 2, inv_cell_ = 0.125f;
  std::size_t max_cells_ = 0;
  std::array<Grid, kOffsets> grids_;
  std::vector<std::uint32_t> index_;  // the built points' indices in the cloud
  std::vector<std::uint32_t> cell_;   // per built point: its cell in the grid being built (index + 1, or 0)
  std::vector<float> w_;              // per point of the cloud
};

}  // namespace ovicut::cloud
