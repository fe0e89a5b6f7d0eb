#include "algo/cloud/area_weights.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ovicut::cloud {
namespace {
constexpr std::uint32_t kMinPlanePoints = 6;
std::uint64_t mix(std::uint64_t k) { return (k * 0x9E3779B97F4A7C15ull) ^ (k >> 29); }
}  // namespace

void AreaWeights::reserve(std::size_t max_cells, float voxel_mm, float cell_mm, std::size_t max_points) {
  index_.reserve(max_points);
  cell_.reserve(max_points);
  w_.reserve(max_points);
  voxel_ = voxel_mm;
  inv_cell_ = 1.0f / cell_mm;
  max_cells_ = max_cells;
  std::size_t slots = 16;
  while (slots < 2 * max_cells) slots *= 2;
  // the face centres of the cell: each grid is offset by half a cell along two axes
  static constexpr std::array<std::array<float, 3>, kOffsets> kOffset{
      {{0.f, 0.f, 0.f}, {0.5f, 0.5f, 0.f}, {0.5f, 0.f, 0.5f}, {0.f, 0.5f, 0.5f}}};
  for (int k = 0; k < kOffsets; ++k) {
    Grid& g = grids_[static_cast<std::size_t>(k)];
    const auto& o = kOffset[static_cast<std::size_t>(k)];
    g.offset = Eigen::Vector3f(o[0], o[1], o[2]);
    g.cells.reserve(max_cells);
    g.table.assign(slots, 0);
  }
}

std::uint64_t AreaWeights::key_of(const Grid& g, const Point& p) const {
  auto q = [this](float v, float o) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv_cell_ + o)) + (1 << 20)) & 0x1FFFFF;
  };
  return (q(p.x(), g.offset.x()) << 42) | (q(p.y(), g.offset.y()) << 21) | q(p.z(), g.offset.z());
}

std::uint32_t AreaWeights::find(const Grid& g, std::uint64_t key) {
  const std::size_t mask = g.table.size() - 1;
  for (std::size_t i = mix(key) & mask;; i = (i + 1) & mask) {
    const std::uint32_t v = g.table[i];
    if (v == 0 || g.cells[v - 1].key == key) return v;
  }
}

std::uint32_t AreaWeights::find_or_add(Grid& g, std::uint64_t key, const Point& p) const {
  const std::size_t mask = g.table.size() - 1;
  for (std::size_t i = mix(key) & mask;; i = (i + 1) & mask) {
    const std::uint32_t v = g.table[i];
    if (v != 0 && g.cells[v - 1].key == key) return v;
    if (v == 0) {
      if (g.cells.size() >= max_cells_) return 0;
      Cell c;
      c.key = key;
      c.o = p;
      g.cells.push_back(c);
      g.table[i] = static_cast<std::uint32_t>(g.cells.size());
      return g.table[i];
    }
  }
}

void AreaWeights::build(std::span<const Point> pts, float z_lo, float z_hi) {
  const std::size_t n = std::min(pts.size(), w_.capacity());
  index_.clear();
  w_.assign(n, mean_weight());
  for (std::size_t i = 0; i < n; ++i)
    if (pts[i].z() >= z_lo && pts[i].z() <= z_hi) {
      index_.push_back(static_cast<std::uint32_t>(i));
      w_[i] = 0;
    }
  const float share = 1.0f / static_cast<float>(kOffsets);
  for (Grid& g : grids_) {
    build_grid(g, pts);
    for (std::size_t j = 0; j < index_.size(); ++j)
      w_[index_[j]] += share * (cell_[j] == 0 ? mean_weight() : g.cells[cell_[j] - 1].w);
  }
}

void AreaWeights::build_grid(Grid& g, std::span<const Point> pts) {
  std::fill(g.table.begin(), g.table.end(), 0u);
  g.cells.clear();
  cell_.clear();
  for (const std::uint32_t i : index_) {
    const Point& p = pts[i];
    const std::uint32_t v = find_or_add(g, key_of(g, p), p);
    cell_.push_back(v);
    if (v == 0) continue;
    Cell& c = g.cells[v - 1];
    const Eigen::Vector3f q = p - c.o;
    c.s += q;
    c.ss += Eigen::Matrix<float, 6, 1>(q.x() * q.x(), q.x() * q.y(), q.x() * q.z(), q.y() * q.y(), q.y() * q.z(),
                                       q.z() * q.z());
    ++c.n;
  }
  const float cell = 1.0f / inv_cell_, H2 = cell * cell;
  for (Cell& c : g.cells) {
    // A cell too sparse or too round for a plane: the mean over orientations.
    c.w = H2 / 1.5f / static_cast<float>(std::max<std::uint32_t>(c.n, 1));
    if (c.n < kMinPlanePoints) continue;
    const float inv = 1.0f / static_cast<float>(c.n);
    const Eigen::Vector3f m = c.s * inv;
    Eigen::Matrix3f C;
    C << c.ss(0) * inv - m.x() * m.x(), c.ss(1) * inv - m.x() * m.y(), c.ss(2) * inv - m.x() * m.z(), 0,
        c.ss(3) * inv - m.y() * m.y(), c.ss(4) * inv - m.y() * m.z(), 0, 0, c.ss(5) * inv - m.z() * m.z();
    C(1, 0) = C(0, 1);
    C(2, 0) = C(0, 2);
    C(2, 1) = C(1, 2);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es;
    es.computeDirect(C);
    const Eigen::Vector3f ev = es.eigenvalues();
    // A plane: the smallest spread well below the other two (a patch, not a
    // line of points along an edge or a blob across two surfaces).
    if (!(ev(1) > 4.0f * ev(0)) || !ev.allFinite()) continue;
    const Eigen::Vector3f n = es.eigenvectors().col(0);
    const float l1 = n.cwiseAbs().sum();
    // the cell's area, shared by its points (at least what they stand for
    // as voxels: a sparsely seen patch still counts by its area)
    if (l1 >= 1.0f) c.w = H2 / l1 / static_cast<float>(c.n);
  }
}

float AreaWeights::weight(const Point& p) const {
  float w = 0;
  for (const Grid& g : grids_) {
    const std::uint32_t v = g.table.empty() ? 0 : find(g, key_of(g, p));
    w += v == 0 ? mean_weight() : g.cells[v - 1].w;
  }
  return w / static_cast<float>(kOffsets);
}

}  // namespace ovicut::cloud
