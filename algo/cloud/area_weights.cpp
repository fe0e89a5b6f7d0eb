#include "algo/cloud/area_weights.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ovicut::cloud {
namespace {
constexpr std::uint32_t kMinPlanePoints = 6;
std::uint64_t mix(std::uint64_t k) { return (k * 0x9E3779B97F4A7C15ull) ^ (k >> 29); }
}  // namespace

void AreaWeights::reserve(std::size_t max_cells, float voxel_mm, float cell_mm) {
  voxel_ = voxel_mm;
  inv_cell_ = 1.0f / cell_mm;
  max_cells_ = max_cells;
  cells_.reserve(max_cells);
  std::size_t slots = 16;
  while (slots < 2 * max_cells) slots *= 2;
  table_.assign(slots, 0);
}

std::uint64_t AreaWeights::key_of(const Point& p) const {
  auto q = [this](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv_cell_)) + (1 << 20)) & 0x1FFFFF;
  };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

std::uint32_t AreaWeights::find(std::uint64_t key) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = mix(key) & mask;; i = (i + 1) & mask) {
    const std::uint32_t v = table_[i];
    if (v == 0 || cells_[v - 1].key == key) return v;
  }
}

std::uint32_t AreaWeights::find_or_add(std::uint64_t key, const Point& p) {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = mix(key) & mask;; i = (i + 1) & mask) {
    const std::uint32_t v = table_[i];
    if (v != 0 && cells_[v - 1].key == key) return v;
    if (v == 0) {
      if (cells_.size() >= max_cells_) return 0;
      Cell c;
      c.key = key;
      c.o = p;
      cells_.push_back(c);
      table_[i] = static_cast<std::uint32_t>(cells_.size());
      return table_[i];
    }
  }
}

void AreaWeights::build(std::span<const Point> pts) {
  std::fill(table_.begin(), table_.end(), 0u);
  cells_.clear();
  for (const Point& p : pts) {
    const std::uint32_t v = find_or_add(key_of(p), p);
    if (v == 0) continue;
    Cell& c = cells_[v - 1];
    const Eigen::Vector3f q = p - c.o;
    c.s += q;
    c.ss += Eigen::Matrix<float, 6, 1>(q.x() * q.x(), q.x() * q.y(), q.x() * q.z(), q.y() * q.y(), q.y() * q.z(),
                                       q.z() * q.z());
    ++c.n;
  }
  const float cell = 1.0f / inv_cell_, H2 = cell * cell;
  for (Cell& c : cells_) {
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
  if (table_.empty()) return mean_weight();
  const std::uint32_t v = find(key_of(p));
  return v == 0 ? mean_weight() : cells_[v - 1].w;
}

}  // namespace ovicut::cloud
