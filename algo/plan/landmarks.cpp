#include "algo/plan/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ovicut::plan {
namespace {

constexpr double kTipFitRadiusMm = 25.0;  // points round the farthest one used for the end's sphere
constexpr std::size_t kTipFitMinPoints = 20;

// The farthest point of a foreleg, from the sphere fitted to the points
// within kTipFitRadiusMm of the farthest sample: the end of a limb is
// rounded, the scans see its outermost band only at grazing angles, so the
// farthest sample is a noisy pick from a sparse band, up to ~3 mm too high or
// low. The fitted end's farthest point from the centre line (at the sphere
// centre's height) is what the definition asks for, without the noise. Falls
// back to the sample when the fit is ill-posed.
Vec3 refine_tip(std::span<const cloud::Point> cloud, const Vec3& tip, const Eigen::Vector2d& centre) {
  // Algebraic sphere fit: |p|^2 = 2 c.p + d, linear in (c, d); centred on tip.
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  std::size_t n = 0;
  const double r2 = kTipFitRadiusMm * kTipFitRadiusMm;
  for (const auto& p : cloud) {
    const Vec3 q = p.cast<double>() - tip;
    if (q.squaredNorm() > r2) continue;
    const Eigen::Vector4d row(2 * q.x(), 2 * q.y(), 2 * q.z(), 1.0);
    A += row * row.transpose();
    b += row * q.squaredNorm();
    ++n;
  }
  if (n < kTipFitMinPoints) return tip;
  const Eigen::Vector4d x = A.ldlt().solve(b);
  const Vec3 c = x.head<3>();
  const double rr = x(3) + c.squaredNorm();
  if (!x.allFinite() || rr <= 0) return tip;
  const double r = std::sqrt(rr);
  const Vec3 cw = c + tip;
  Eigen::Vector2d h = cw.head<2>() - centre;
  // A plausible end: a radius of a limb, its centre inward of the sample.
  if (r < 5.0 || r > 2 * kTipFitRadiusMm || h.norm() < 1e-6 || (tip - cw).norm() > 1.5 * r) return tip;
  h.normalize();
  return Vec3(cw.x() + r * h.x(), cw.y() + r * h.y(), cw.z());
}

}  // namespace

Expected<Landmarks, PlanError> find_landmarks(std::span<const cloud::Point> cloud, const PlanParams& prm) {
  if (cloud.size() < 100)
    return unexpected(make_error(PlanErrorCode::EmptyCloud, "empty cloud: %zu points after filtering", cloud.size()));
  Landmarks lm;
  float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
  for (const auto& p : cloud) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  lm.z_min = zmin;
  lm.z_max = zmax;
  const double h = zmax - zmin;
  const double m0 = zmin + h / 3, m1 = zmin + 2 * h / 3;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (const auto& p : cloud)
    if (p.z() >= m0 && p.z() <= m1) {
      sum += p.head<2>().cast<double>();
      ++n;
    }
  if (n == 0) return unexpected(make_error(PlanErrorCode::EmptyCloud, "no points in the middle third of the height"));
  const Eigen::Vector2d c = sum / static_cast<double>(n);
  lm.centre = c;
  double body_reach = 0;
  for (const auto& p : cloud)
    if (p.z() >= m0 && p.z() <= m1) body_reach = std::max(body_reach, (p.head<2>().cast<double>() - c).norm());
  const double r2 = prm.centre_radius_mm * prm.centre_radius_mm;
  double z_neck = std::numeric_limits<double>::max();
  for (const auto& p : cloud)
    if ((p.head<2>().cast<double>() - c).squaredNorm() <= r2) z_neck = std::min(z_neck, static_cast<double>(p.z()));
  if (z_neck == std::numeric_limits<double>::max())
    return unexpected(
        make_error(PlanErrorCode::EmptyCloud, "no points within %.0f mm of the centre line", prm.centre_radius_mm));
  lm.z_neck = z_neck;
  lm.z_hindleg = zmax;
  const double top = z_neck + 0.5 * (zmax - z_neck);
  std::array<double, 2> best{-1.0, -1.0};
  for (const auto& p : cloud) {
    if (p.z() < z_neck || p.z() > top) continue;
    const Eigen::Vector2d d = p.head<2>().cast<double>() - c;
    const int side = d.y() < 0 ? 0 : 1;
    const double r = d.norm();
    if (r > best[static_cast<std::size_t>(side)]) {
      best[static_cast<std::size_t>(side)] = r;
      lm.foreleg_tip[static_cast<std::size_t>(side)] = p.cast<double>();
    }
  }
  for (int s = 0; s < 2; ++s) {
    const double need = body_reach + prm.foreleg_min_reach_mm;
    if (best[static_cast<std::size_t>(s)] >= need)
      lm.foreleg_tip[static_cast<std::size_t>(s)] = refine_tip(cloud, lm.foreleg_tip[static_cast<std::size_t>(s)], c);
    if (best[static_cast<std::size_t>(s)] < need)
      return unexpected(make_error(PlanErrorCode::MissingForeleg,
                                   "missing foreleg on the %s side: farthest point %.0f mm from the centre line, "
                                   "a foreleg reaches at least %.0f mm",
                                   s == 0 ? "low-y" : "high-y", std::max(0.0, best[static_cast<std::size_t>(s)]),
                                   need));
  }
  lm.z_foreleg = 0.5 * (lm.foreleg_tip[0].z() + lm.foreleg_tip[1].z());
  if (!(lm.z_neck < lm.z_foreleg && lm.z_foreleg < lm.z_hindleg))
    return unexpected(make_error(PlanErrorCode::LandmarksOutOfOrder,
                                 "landmarks out of order: z_neck %.1f, z_foreleg %.1f, z_hindleg %.1f mm "
                                 "(need z_neck < z_foreleg < z_hindleg)",
                                 lm.z_neck, lm.z_foreleg, lm.z_hindleg));
  const double height = lm.z_hindleg - lm.z_neck;
  if (height < prm.height_min_mm || height > prm.height_max_mm)
    return unexpected(make_error(PlanErrorCode::HeightOutOfRange,
                                 "height out of range: z_hindleg - z_neck = %.0f mm, allowed %.0f..%.0f mm", height,
                                 prm.height_min_mm, prm.height_max_mm));
  return lm;
}

std::array<double, 6> cut_heights(const Landmarks& lm, const PlanParams& prm) {
  std::array<double, 6> z{};
  z[0] = lm.z_neck + prm.neck_ratio * (lm.z_foreleg - lm.z_neck);
  for (std::size_t i = 0; i < 5; ++i) z[i + 1] = lm.z_foreleg + prm.ratios[i] * (lm.z_hindleg - lm.z_foreleg);
  return z;
}

}  // namespace ovicut::plan
