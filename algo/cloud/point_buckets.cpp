#include "algo/cloud/point_buckets.hpp"

#include <algorithm>
#include <cmath>

namespace ovicut::cloud {
namespace {

struct Found {
  float d2;
  std::uint32_t i;
};

bool before(const Found& a, const Found& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.i < b.i); }

// The k best so far, sorted (insertion into at most k entries).
struct Best {
  Found* f;
  std::size_t k, n = 0;
  void offer(const Found& c) {
    if (n == k && !before(c, f[k - 1])) return;
    std::size_t j = n < k ? n++ : k - 1;
    while (j > 0 && before(c, f[j - 1])) {
      f[j] = f[j - 1];
      --j;
    }
    f[j] = c;
  }
};

}  // namespace

void PointBuckets::reserve(std::size_t max_points, std::size_t max_cells) {
  max_points_ = max_points;
  max_cells_ = std::max<std::size_t>(max_cells, 1);
  order_.reserve(max_points);
  cell_of_.reserve(max_points);
  start_.reserve(max_cells_ + 1);
}

bool PointBuckets::build(std::span<const Point> pts, float cell_mm) {
  pts_ = {};
  nx_ = ny_ = nz_ = 0;
  if (pts.size() > max_points_ || !(cell_mm > 0.f)) return false;
  if (pts.empty()) return true;
  Point lo = pts[0], hi = pts[0];
  for (const Point& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Point ext = hi - lo;
  float cell = cell_mm;
  // (in double: a first guess may be far beyond any integer type)
  auto cells_at = [&](float c) {
    auto d = [&](float e) { return std::floor(static_cast<double>(e) / static_cast<double>(c)) + 1.0; };
    return d(ext.x()) * d(ext.y()) * d(ext.z());
  };
  while (cells_at(cell) > static_cast<double>(max_cells_)) cell *= 1.25f;
  auto dim = [&](float e) { return static_cast<std::size_t>(e / cell) + 1; };
  cell_ = cell;
  inv_ = 1.f / cell;
  lo_ = lo;
  nx_ = static_cast<int>(dim(ext.x()));
  ny_ = static_cast<int>(dim(ext.y()));
  nz_ = static_cast<int>(dim(ext.z()));
  const std::size_t ncells =
      static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * static_cast<std::size_t>(nz_);
  auto axis = [&](float v, float l, int n) { return std::min(static_cast<int>((v - l) * inv_), n - 1); };
  start_.assign(ncells + 1, 0);
  cell_of_.clear();
  for (const Point& p : pts) {
    const auto c =
        static_cast<std::uint32_t>((static_cast<std::size_t>(axis(p.z(), lo.z(), nz_)) * static_cast<std::size_t>(ny_) +
                                    static_cast<std::size_t>(axis(p.y(), lo.y(), ny_))) *
                                       static_cast<std::size_t>(nx_) +
                                   static_cast<std::size_t>(axis(p.x(), lo.x(), nx_)));
    cell_of_.push_back(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  order_.resize(pts.size());
  // Scatter in index order through a running cursor per cell (start_[c],
  // advanced), then shift back: ascending indices within each cell.
  for (std::size_t i = 0; i < pts.size(); ++i) order_[start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = ncells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
  pts_ = pts;
  return true;
}

std::size_t PointBuckets::knn(const Point& q, std::size_t k, std::uint32_t* idx, float* d2) const {
  if (pts_.empty() || k == 0 || !q.allFinite()) return 0;
  k = std::min(k, pts_.size());
  constexpr std::size_t kMaxK = 256;
  k = std::min(k, kMaxK);
  Found found[kMaxK];
  Best best{found, k};
  // q's cell, unclamped (q may lie outside the box); kept in a range where
  // the ring arithmetic cannot overflow.
  auto cell_axis = [&](float v, float l) {
    return static_cast<int>(std::clamp(std::floor((v - l) * inv_), -1.0e6f, 1.0e6f));
  };
  const int cx = cell_axis(q.x(), lo_.x()), cy = cell_axis(q.y(), lo_.y()), cz = cell_axis(q.z(), lo_.z());
  auto gap = [](int c, int n) { return std::max({0, -c, c - (n - 1)}); };
  auto reach = [](int c, int n) { return std::max(c, (n - 1) - c); };
  const int r0 = std::max({gap(cx, nx_), gap(cy, ny_), gap(cz, nz_)});
  const int rmax = std::max({reach(cx, nx_), reach(cy, ny_), reach(cz, nz_)});
  // Points of cells x0..x1 of row (y, z): contiguous in order_.
  auto scan_row = [&](int x0, int x1, int y, int z) {
    x0 = std::max(x0, 0);
    x1 = std::min(x1, nx_ - 1);
    if (x0 > x1) return;
    const std::size_t row =
        (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(y)) *
        static_cast<std::size_t>(nx_);
    const std::uint32_t b = start_[row + static_cast<std::size_t>(x0)],
                        e = start_[row + static_cast<std::size_t>(x1) + 1];
    for (std::uint32_t j = b; j < e; ++j) {
      const std::uint32_t i = order_[j];
      const Point& p = pts_[i];
      const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
      best.offer(Found{dx * dx + dy * dy + dz * dz, i});
    }
  };
  for (int r = r0; r <= rmax; ++r) {
    for (int z = std::max(cz - r, 0); z <= std::min(cz + r, nz_ - 1); ++z) {
      const bool zface = z == cz - r || z == cz + r;
      for (int y = std::max(cy - r, 0); y <= std::min(cy + r, ny_ - 1); ++y) {
        if (zface || y == cy - r || y == cy + r) {
          scan_row(cx - r, cx + r, y, z);
        } else {
          scan_row(cx - r, cx - r, y, z);
          if (r > 0) scan_row(cx + r, cx + r, y, z);
        }
      }
    }
    // Every point not yet seen is at least r cells away (less a margin for
    // the rounding of the cell coordinates).
    const float bound = (static_cast<float>(r) - 0.01f) * cell_;
    if (best.n == k && r > 0 && found[k - 1].d2 < bound * bound) break;
  }
  for (std::size_t j = 0; j < best.n; ++j) {
    idx[j] = found[j].i;
    d2[j] = found[j].d2;
  }
  return best.n;
}

}  // namespace ovicut::cloud
