#include "algo/plan/tip_visibility.hpp"

#include <algorithm>
#include <cmath>

namespace ovicut::plan {
namespace {
constexpr int kTurnSteps = 36;         // around the end's axis: ~2.5 mm apart on a 14 mm band
constexpr double kMissMm = 4.0;        // two voxels: no point this near, the surface there is not in the cloud
constexpr double kCellMm = 4.0;        // occupancy cell: two voxels, so a seen surface leaves no gap
constexpr double kEndSkipMm = 6.0;     // beyond the sphere, within which the ray is not tested
constexpr double kBeyondMm = 1.0;      // beyond the largest distance by more than the voxels' scatter
constexpr double kBeyondStepMm = 0.5;  // depth step on the far cap
constexpr double kPi = 3.14159265358979323846;
// end_finder's area of a band point is a = r_k^2 (r_k: the distance to its
// k-th neighbour, k = 8), standing for pi r_k^2 / k of surface
constexpr double kMm2PerArea = kPi / 8.0;

// Whether the cloud holds a counted point within kMissMm of q: is the
// surface there in the cloud? (brute force: `near` is a leg's end, a few
// hundred points)
bool in_cloud(const Vec3& q, std::span<const cloud::Point> near, std::span<const std::uint8_t> good) {
  const cloud::Point qf = q.cast<float>();
  constexpr auto miss2 = static_cast<float>(kMissMm * kMissMm);
  for (std::size_t j = 0; j < near.size(); ++j)
    if (good[j] && (near[j] - qf).squaredNorm() <= miss2) return true;
  return false;
}
}  // namespace

void TipVisibility::reserve(std::size_t max_scans, std::size_t max_cells) {
  scanners_.reserve(max_scans);
  max_cells_ = max_cells;
  bits_.reserve((max_cells + 63) / 64);
}

bool TipVisibility::set_scanners(std::span<const Pose> scanners) {
  scanners_.clear();
  if (scanners.size() > scanners_.capacity()) return false;
  scanners_.assign(scanners.begin(), scanners.end());
  built_ = false;
  return true;
}

void TipVisibility::build(std::span<const cloud::Point> pts) {
  built_ = true;
  bits_.clear();
  dim_ = {0, 0, 0};
  if (pts.empty() || max_cells_ == 0) return;
  Eigen::Vector3f lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo_ = lo.cast<double>() - Vec3::Constant(kCellMm);
  hi_ = hi.cast<double>() + Vec3::Constant(kCellMm);
  cell_ = kCellMm;
  for (;;) {
    std::size_t n = 1;
    for (int k = 0; k < 3; ++k) {
      dim_[k] = static_cast<std::int64_t>(std::ceil((hi_[k] - lo_[k]) / cell_));
      n *= static_cast<std::size_t>(dim_[k]);
    }
    if (n <= max_cells_) {
      bits_.assign((n + 63) / 64, 0);
      break;
    }
    cell_ *= 2;
  }
  for (const auto& p : pts) {
    const Vec3 q = (p.cast<double>() - lo_) / cell_;
    const auto i = static_cast<std::int64_t>(q.x()), j = static_cast<std::int64_t>(q.y()),
               k = static_cast<std::int64_t>(q.z());
    const auto c = static_cast<std::size_t>((k * dim_[1] + j) * dim_[0] + i);
    bits_[c / 64] |= std::uint64_t{1} << (c % 64);
  }
}

bool TipVisibility::occupied(const Vec3& p) const {
  const Vec3 q = (p - lo_) / cell_;
  if ((q.array() < 0).any()) return false;
  const auto i = static_cast<std::int64_t>(q.x()), j = static_cast<std::int64_t>(q.y()),
             k = static_cast<std::int64_t>(q.z());
  if (i >= dim_[0] || j >= dim_[1] || k >= dim_[2]) return false;
  const auto c = static_cast<std::size_t>((k * dim_[1] + j) * dim_[0] + i);
  return (bits_[c / 64] >> (c % 64)) & 1u;
}

bool TipVisibility::seen(const Vec3& q, const Vec3& normal, const Vec3& end_centre, double end_radius,
                         const ScanView& view) const {
  const double cos_inc = std::cos(view.max_incidence_deg * kPi / 180.0);
  const double half_h = 0.5 * view.fov_h_deg * kPi / 180.0, half_v = 0.5 * view.fov_v_deg * kPi / 180.0;
  const double skip2 = (end_radius + kEndSkipMm) * (end_radius + kEndSkipMm);
  for (const Pose& T : scanners_) {
    const Vec3 v = T.R.transpose() * (q - T.t);  // q in {S}
    const double range = v.norm();
    if (v.z() <= 0 || range < view.range_min_mm || range > view.range_max_mm) continue;
    if (std::atan2(std::abs(v.x()), v.z()) > half_h || std::atan2(std::abs(v.y()), v.z()) > half_v) continue;
    const Vec3 d = (T.t - q) / range;
    if (normal.dot(d) < cos_inc) continue;
    // the ray through the occupancy, from the sample to where it leaves the cloud's box
    double s_end = range;
    for (int k = 0; k < 3; ++k) {
      if (d[k] > 1e-12) s_end = std::min(s_end, (hi_[k] - q[k]) / d[k]);
      if (d[k] < -1e-12) s_end = std::min(s_end, (lo_[k] - q[k]) / d[k]);
    }
    bool blocked = false;
    for (double s = 0; s <= s_end && !blocked; s += 0.25 * cell_) {
      const Vec3 p = q + s * d;
      if ((p - end_centre).squaredNorm() < skip2) continue;
      blocked = occupied(p);
    }
    if (!blocked) return true;
  }
  return false;
}

BandHole TipVisibility::band_hole(std::span<const cloud::Point> occluders, std::span<const cloud::Point> near,
                                  std::span<const std::uint8_t> good, std::span<const double> area,
                                  const BandOnEnd& band, const ScanView& view) {
  BandHole out;
  if (!built_) build(occluders);
  const Vec3& m = band.end_centre;
  const double R = band.end_radius;
  if (R <= 0) return out;
  double whole = 0, moment = 0;
  for (std::size_t i = 0; i < near.size(); ++i) {
    if (area[i] <= 0) continue;
    whole += area[i];
    out.band_mm2 += area[i];
    // the mirror about the end's centre height: as far from the centre line
    const Vec3 q(near[i].x(), near[i].y(), 2 * m.z() - near[i].z());
    if (in_cloud(q, near, good)) continue;
    out.missing_mm2 += area[i];
    const Vec3 n = (q - m).normalized();
    if (!seen(q, n, m, R, view)) continue;
    out.missing_seen_mm2 += area[i];
    whole += area[i];
    moment += area[i] * (q.z() - band.tip.z());
  }
  out.shift_z = whole > 0 ? moment / whole : 0.0;
  out.band_mm2 *= kMm2PerArea;
  out.missing_mm2 *= kMm2PerArea;
  out.missing_seen_mm2 *= kMm2PerArea;
  // beyond the largest distance: the fitted sphere's far cap, where the
  // cloud holds no point and a pose would see one, hides the true extreme
  Eigen::Vector2d u2 = m.head<2>() - band.centre_line;
  const double overshoot = u2.norm() + R - band.d_max;
  if (u2.norm() > 0 && overshoot > kBeyondMm) {
    u2.normalize();
    const Vec3 u(u2.x(), u2.y(), 0), e1 = Vec3::UnitZ(), e2 = u.cross(e1);
    const double depth = std::min(overshoot - kBeyondMm, R);
    const int steps = std::max(1, static_cast<int>(std::ceil(depth / kBeyondStepMm)));
    const double dt = depth / steps, dA = 2 * kPi * R * dt / kTurnSteps;
    for (int it = 0; it < steps; ++it) {
      const double ct = 1.0 - (it + 0.5) * dt / R, st = std::sqrt(std::max(0.0, 1.0 - ct * ct));
      for (int ip = 0; ip < kTurnSteps; ++ip) {
        const double ph = 2 * kPi * (ip + 0.5) / kTurnSteps;
        const Vec3 n = ct * u + st * (std::cos(ph) * e1 + std::sin(ph) * e2);
        const Vec3 q = m + R * n;
        if ((q.head<2>() - band.centre_line).norm() < band.d_max + kBeyondMm) continue;
        if (in_cloud(q, near, good)) continue;
        out.beyond_missing_mm2 += dA;
        if (seen(q, n, m, R, view)) out.beyond_seen_mm2 += dA;
      }
    }
  }
  return out;
}

}  // namespace ovicut::plan
