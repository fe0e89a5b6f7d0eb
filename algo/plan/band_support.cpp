#include "algo/plan/band_support.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace ovicut::plan {
namespace {
constexpr std::size_t kMinFitPoints = 8;
}  // namespace

BandShape band_shape(std::span<const cloud::Point> pts, std::span<const double> area, const Vec3& centroid) {
  BandShape out;
  // The sphere |q - m|^2 = r^2 about the centroid (q = p - centroid) is
  // linear in (m, k = r^2 - |m|^2): 2 q.m + k = |q|^2.
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (area[i] <= 0) continue;
    const Vec3 q = pts[i].cast<double>() - centroid;
    const Eigen::Vector4d row(2 * q.x(), 2 * q.y(), 2 * q.z(), 1.0);
    A += area[i] * row * row.transpose();
    b += area[i] * row * q.squaredNorm();
    ++n;
  }
  if (n < kMinFitPoints) return out;
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return out;
  const Eigen::Vector4d x = ldlt.solve(b);
  const Vec3 m = x.head<3>();
  const double r2 = x(3) + m.squaredNorm();
  if (!x.allFinite() || r2 <= 0) return out;
  out.fitted = true;
  out.end_centre = centroid + m;
  out.end_radius = std::sqrt(r2);
  out.centroid_shift_z = -m.z();
  return out;
}

}  // namespace ovicut::plan
