#include "algo/plan/centre_line.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "algo/plan/cell_key.hpp"

namespace ovicut::plan {
namespace {
constexpr double kTwoPi = 6.283185307179586;
}

MiddleThird middle_third(std::span<const cloud::Point> pts) {
  float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
  for (const auto& p : pts) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  MiddleThird m;
  if (pts.empty()) return m;
  m.z_min = zmin;
  m.z_max = zmax;
  const double h = m.z_max - m.z_min;
  m.lo = m.z_min + h / 3;
  m.hi = m.z_min + 2 * h / 3;
  return m;
}

void CentreLine::reserve(std::size_t max_points) {
  keys_.reserve(max_points);
  polar_.reserve(max_points);
  seq_.reserve(kBins);
  grid_.assign(kMaxSlices * kBins, Bin{});
  drop_.assign(kMaxSlices * kBins, 0);
  c0_.assign(kMaxSlices, Eigen::Vector2d::Zero());
}

void CentreLine::add(const Eigen::Vector2d& at, double len) {
  length_ += len;
  moment_ += len * at;
  second_ += len * at.squaredNorm();
}

void CentreLine::bin_slice(std::size_t first, std::size_t last, std::size_t s_index) {
  // the polar origin: the mean of the occupied cells (inside a convex
  // section; a few strays move it, not the contour measured about it)
  Eigen::Vector2d c0 = Eigen::Vector2d::Zero();
  std::size_t cells = 0;
  {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    std::size_t m = 0;
    for (std::size_t i = first; i < last; ++i) {
      s += Eigen::Vector2d(keys_[i].x, keys_[i].y), ++m;
      if ((i + 1 == last || keys_[i + 1].key != keys_[i].key) && m > 0) {
        c0 += s / static_cast<double>(m);
        ++cells;
        s.setZero();
        m = 0;
      }
    }
  }
  if (cells == 0) return;
  c0 /= static_cast<double>(cells);
  c0_[s_index] = c0;
  // polar bins about c0: per bin the median radius of its kept points (of
  // all its points where the filter kept none: a sparsely seen flank) at
  // their mean angle
  const double dtheta = kTwoPi / kBins;
  polar_.clear();
  for (std::size_t i = first; i < last; ++i) {
    const Eigen::Vector2d d = Eigen::Vector2d(keys_[i].x, keys_[i].y) - c0;
    double th = std::atan2(d.y(), d.x());
    if (th < 0) th += kTwoPi;
    const int b = std::min(kBins - 1, static_cast<int>(th / dtheta));
    polar_.push_back({b, keys_[i].kept, static_cast<float>(d.norm()), static_cast<float>(th)});
  }
  std::sort(polar_.begin(), polar_.end(), [](const Polar& a, const Polar& b) {
    if (a.bin != b.bin) return a.bin < b.bin;
    if (a.kept != b.kept) return a.kept > b.kept;
    return a.r < b.r;
  });
  for (std::size_t i = 0; i < polar_.size();) {
    std::size_t j = i, nk = 0;
    for (; j < polar_.size() && polar_[j].bin == polar_[i].bin; ++j) nk += polar_[j].kept;
    const std::size_t n = nk > 0 ? nk : j - i;
    double th = 0;
    for (std::size_t k = i; k < i + n; ++k) th += polar_[k].theta;
    Bin& b = bin(s_index, polar_[i].bin);
    b.n = static_cast<int>(n);
    b.kept = nk > 0;
    b.r = n % 2 ? polar_[i + n / 2].r : 0.5f * (polar_[i + n / 2 - 1].r + polar_[i + n / 2].r);
    b.theta = static_cast<float>(th / static_cast<double>(n));
    i = j;
  }
}

void CentreLine::confirm(std::size_t slices) {
  std::fill(drop_.begin(), drop_.begin() + static_cast<std::ptrdiff_t>(slices * kBins), 0);
  for (std::size_t s = 0; s < slices; ++s)
    for (int k = 0; k < kBins; ++k) {
      const Bin& b = bin(s, k);
      if (b.n == 0 || b.kept) continue;
      bool ok = false;
      for (std::size_t t = s == 0 ? 1 : s - 1; t <= s + 1 && t < slices && !ok; t += 2)
        for (int dk = -1; dk <= 1 && !ok; ++dk) {
          const Bin& o = bin(t, (k + dk + kBins) % kBins);
          ok = o.n > 0 && (xy(t, o) - xy(s, b)).norm() <= kConsistMm;
        }
      if (!ok) drop_[s * kBins + static_cast<std::size_t>(k)] = 1;
    }
  for (std::size_t i = 0; i < slices * kBins; ++i)
    if (drop_[i]) grid_[i].n = 0;
}

void CentreLine::measure_slice(std::size_t s_index) {
  const double dtheta = kTwoPi / kBins;
  // the polyline through the bins in angle order; a link longer than the
  // gap is not bridged
  seq_.clear();
  for (int k = 0; k < kBins; ++k)
    if (bin(s_index, k).n > 0) seq_.push_back(k);
  const std::size_t m = seq_.size();
  if (m == 0) return;
  const double gap2 = kMaxLinkMm * kMaxLinkMm;
  auto at = [&](std::size_t i) { return xy(s_index, bin(s_index, seq_[i % m])); };
  auto linked = [&](std::size_t i) {  // seq i to seq i + 1 (circular)
    return m > 1 && (at(i + 1) - at(i)).squaredNorm() <= gap2;
  };
  // start after a missing link (none: a closed contour)
  std::size_t start = 0;
  bool closed = true;
  for (std::size_t i = 0; i < m; ++i)
    if (!linked(i)) {
      start = i + 1;
      closed = false;
      break;
    }
  // runs of linked bins
  for (std::size_t i = 0; i < m;) {
    std::size_t j = i;
    while (j + 1 < m + (closed ? 1 : 0) && linked(start + j)) {
      ++j;
      if (closed && j == m) break;
    }
    if (j > i) {
      for (std::size_t k = i; k < j; ++k) {
        const Eigen::Vector2d a = at(start + k), c = at(start + k + 1);
        add(0.5 * (a + c), (c - a).norm());
      }
      if (!closed) {
        // the ends: a bin's mean lies inside the curve's end by the arc from
        // the bin's inner edge to it (the curve covers twice that of the
        // bin); where the samples there lie farther apart than a bin (a flank
        // seen at grazing incidence), the curve goes on past its last sample
        // by half their spacing on average, the end link's half
        const int k0 = seq_[(start + i) % m], k1 = seq_[(start + j) % m];
        const Bin& b0 = bin(s_index, k0);
        const Bin& b1 = bin(s_index, k1);
        const double e0 =
            std::max(b0.r * ((k0 + 1) * dtheta - b0.theta), 0.5 * (at(start + i + 1) - at(start + i)).norm());
        const double e1 = std::max(b1.r * (b1.theta - k1 * dtheta), 0.5 * (at(start + j) - at(start + j - 1)).norm());
        add(xy(s_index, b0), e0);
        add(xy(s_index, b1), e1);
      }
    }
    i = j + 1;
  }
}

bool CentreLine::estimate(std::span<const cloud::Point> pts, std::span<const std::uint8_t> kept, double lo, double hi,
                          CentreEstimate& out) {
  out = CentreEstimate{};
  if (!(hi > lo)) return false;
  const auto slices =
      std::min<std::uint64_t>(kMaxSlices, static_cast<std::uint64_t>(std::max(1.0, std::round((hi - lo) / kSliceMm))));
  const double t = (hi - lo) / static_cast<double>(slices), inv_cell = 1.0 / kNodeMm;
  keys_.clear();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const cloud::Point& p = pts[i];
    if (p.z() < lo || p.z() > hi || keys_.size() == keys_.capacity()) continue;
    const auto s = std::min<std::uint64_t>(static_cast<std::uint64_t>((p.z() - lo) / t), slices - 1);
    const bool k = kept.empty() || (i < kept.size() && kept[i] != 0);
    keys_.push_back({(s << 42) | cell_key_xy(p.x(), p.y(), inv_cell), p.x(), p.y(), k});
  }
  out.points = keys_.size();
  std::sort(keys_.begin(), keys_.end(), [](const Key& a, const Key& b) { return a.key < b.key; });
  length_ = 0;
  moment_.setZero();
  second_ = 0;
  for (std::size_t i = 0; i < slices * kBins; ++i) grid_[i].n = 0;
  for (std::size_t i = 0; i < keys_.size();) {
    std::size_t j = i;
    while (j < keys_.size() && (keys_[j].key >> 42) == (keys_[i].key >> 42)) ++j;
    bin_slice(i, j, static_cast<std::size_t>(keys_[i].key >> 42));
    i = j;
  }
  confirm(slices);
  for (std::size_t s = 0; s < slices; ++s) measure_slice(s);
  if (!(length_ > 0)) return false;
  out.centre = moment_ / length_;
  out.length_mm = length_;
  out.spread_mm = std::sqrt(std::max(0.0, second_ / length_ - out.centre.squaredNorm()));
  return true;
}

}  // namespace ovicut::plan
