#include "algo/plan/end_finder.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "algo/plan/band_support.hpp"

namespace ovicut::plan {
namespace {
constexpr double kMarginMm = 8.0;         // candidates beyond the band: the band's points need neighbours
constexpr float kRestoreRadiusMm = 4.0f;  // two voxels: the next ring of a 2 mm-sampled surface
constexpr int kRestoreNeighbours = 3;
constexpr int kRestorePasses = 8;  // grows up to ~30 mm into a trimmed end
constexpr std::size_t kAreaK = 8;  // the k of the local-density area
}  // namespace

// Put back the surface the filter removed: grown from the kept points.
void EndFinder::put_back_removed() {
  const std::size_t n = cand_.size();
  const float r2 = kRestoreRadiusMm * kRestoreRadiusMm;
  for (int pass = 0; pass < kRestorePasses; ++pass) {
    next_.assign(good_.begin(), good_.end());
    bool grew = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (good_[i]) continue;
      int k = 0;
      for (std::size_t j = 0; j < n && k < kRestoreNeighbours; ++j)
        if (good_[j] && (cand_[j] - cand_[i]).squaredNorm() <= r2) ++k;
      if (k >= kRestoreNeighbours) next_[i] = 1, grew = true;
    }
    good_.swap(next_);
    if (!grew) break;
  }
}

TipStatus EndFinder::extreme_z(const TipCloud& in, const Eigen::Vector2d& centre, double radius, double z_filtered,
                               int dir, double band_mm, Extreme& out) {
  cand_.clear();
  good_.clear();
  const double r2 = radius * radius;
  for (std::size_t i = 0; i < in.voxels.size(); ++i) {
    const cloud::Point& p = in.voxels[i];
    if (dir < 0 ? p.z() > z_filtered + kMarginMm : p.z() < z_filtered - kMarginMm) continue;
    if (radius > 0 && (p.head<2>().cast<double>() - centre).squaredNorm() > r2) continue;
    if (cand_.size() == cap_) return TipStatus::TooManyCandidates;
    cand_.push_back(p);
    good_.push_back(in.kept.empty() ? 1 : in.kept[i]);
  }
  put_back_removed();
  double z = z_filtered;
  for (std::size_t i = 0; i < cand_.size(); ++i)
    if (good_[i])
      z = dir < 0 ? std::min(z, static_cast<double>(cand_[i].z())) : std::max(z, static_cast<double>(cand_[i].z()));
  double s = 0, ss = 0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < cand_.size(); ++i) {
    const double zi = cand_[i].z();
    if (!good_[i] || std::abs(zi - z) > band_mm) continue;
    s += zi;
    ss += zi * zi;
    ++m;
  }
  out.z = z;
  out.points = m;
  out.sd_z = m > 0 ? std::sqrt(std::max(0.0, ss / static_cast<double>(m) -
                                                 (s / static_cast<double>(m)) * (s / static_cast<double>(m))))
                   : 0.0;
  return TipStatus::Ok;
}

void EndFinder::reserve(std::size_t max_candidates) {
  cap_ = max_candidates;
  cand_.reserve(cap_);
  dist_.reserve(cap_);
  good_.reserve(cap_);
  next_.reserve(cap_);
  area_.reserve(cap_);
}

TipStatus EndFinder::find(const TipCloud& in, const Eigen::Vector2d& centre, double z_lo, double z_hi, int side,
                          double d_filtered, double band_mm, TipEstimate& out) {
  cand_.clear();
  dist_.clear();
  good_.clear();
  const double lo = d_filtered - band_mm - kMarginMm;
  for (std::size_t i = 0; i < in.voxels.size(); ++i) {
    const cloud::Point& p = in.voxels[i];
    if (p.z() < z_lo || p.z() > z_hi) continue;
    const Eigen::Vector2d d = p.head<2>().cast<double>() - centre;
    if ((d.y() < 0 ? 0 : 1) != side) continue;
    const double r = d.norm();
    if (r < lo) continue;
    if (cand_.size() == cap_) return TipStatus::TooManyCandidates;
    cand_.push_back(p);
    dist_.push_back(r);
    good_.push_back(in.kept.empty() ? 1 : in.kept[i]);
  }
  const std::size_t n = cand_.size();
  put_back_removed();
  // the largest distance: the kTipRank-th farthest good point
  std::array<double, kTipRank> far{};
  far.fill(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!good_[i] || dist_[i] <= far.back()) continue;
    std::size_t k = kTipRank - 1;
    for (; k > 0 && far[k - 1] < dist_[i]; --k) far[k] = far[k - 1];
    far[k] = dist_[i];
  }
  if (far.back() < 0) return TipStatus::Empty;
  out.d_max = far.back();
  const double band = far.back() - band_mm;
  double w = 0, szz = 0;
  Vec3 s = Vec3::Zero();
  std::size_t m = 0;
  area_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!good_[i] || dist_[i] < band) continue;
    // local-density area: the squared distance to the k-th nearest good
    // neighbour (pi / k is common to all points and cancels)
    std::array<float, kAreaK> near{};
    near.fill(1e30f);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !good_[j]) continue;
      const float q = (cand_[j] - cand_[i]).squaredNorm();
      if (q >= near.back()) continue;
      std::size_t k = kAreaK - 1;
      for (; k > 0 && near[k - 1] > q; --k) near[k] = near[k - 1];
      near[k] = q;
    }
    if (near.back() >= 1e30f) continue;  // fewer than k neighbours: not a surface patch
    const double a = near.back();
    area_[i] = a;
    const Vec3 p = cand_[i].cast<double>();
    w += a;
    s += a * p;
    szz += a * p.z() * p.z();
    ++m;
  }
  if (m == 0 || w <= 0) return TipStatus::Empty;
  out.tip = s / w;
  out.points = m;
  out.sd_z = std::sqrt(std::max(0.0, szz / w - out.tip.z() * out.tip.z()));
  const BandShape shape = band_shape(cand_, area_, out.tip);
  out.end_fitted = shape.fitted;
  out.end_centre = shape.end_centre;
  out.end_radius = shape.end_radius;
  out.centroid_shift_z = shape.centroid_shift_z;
  return TipStatus::Ok;
}

}  // namespace ovicut::plan
