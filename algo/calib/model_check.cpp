#include "algo/calib/model_check.hpp"

#include <cmath>
#include <limits>

#include "algo/calib/residual_model.hpp"
#include "algo/calib/so3.hpp"

namespace ovicut::calib {
namespace {

constexpr double kChi2Dof6Q95 = 12.592;
constexpr double kOutlierRate = 0.001;
// Pose distance: translation plus rotation at a typical lever arm (mm/rad).
constexpr double kLeverMm = 500.0;

double pose_distance(const Pose& a, const Pose& b) {
  return (a.t - b.t).norm() + kLeverMm * rotation_angle_between(a.R, b.R);
}

// Correlation of whitened residuals between every inlier and its nearest
// inlier in the pose chosen by `which` (0: A, 1: C).
double neighbour_correlation(SampleSpan s, const CalibResult& r, const std::array<Vec6, kMaxSamples>& w, int which) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (r.residuals[i].outlier) continue;
    double best = std::numeric_limits<double>::infinity();
    std::size_t bj = i;
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j == i || r.residuals[j].outlier) continue;
      const double d = which == 0 ? pose_distance(s[i].A, s[j].A) : pose_distance(s[i].C, s[j].C);
      if (d < best) {
        best = d;
        bj = j;
      }
    }
    if (bj == i) continue;
    num += w[i].dot(w[bj]);
    den += w[i].squaredNorm();
  }
  return den > 0 ? num / den : 0.0;
}

}  // namespace

ModelCheck check_model(SampleSpan s, const CalibResult& r) {
  ModelCheck c;
  const NoiseModel fitted{deg2rad(r.noise.rot_deg), r.noise.trans_mm, deg2rad(r.noise.orient_deg)};
  std::array<Vec6, kMaxSamples> w;
  std::size_t m = 0;
  for (std::size_t i = 0; i < s.size() && i < r.residuals.size(); ++i) {
    w[i] = sample_residual(s[i], r.est);
    if (!whiten(sample_covariance(s[i], r.est, fitted), w[i], nullptr)) w[i].setZero();
    if (r.residuals[i].outlier) continue;
    ++m;
    c.tail_count += w[i].squaredNorm() > kChi2Dof6Q95 ? 1 : 0;
  }
  const double dof = 6.0 * static_cast<double>(m) - 18.0;
  c.prior_variance_factor = r.noise.estimated ? r.noise.prior_variance_factor : r.variance_factor;
  c.prior_band = dof > 0 ? 1.96 * std::sqrt(2.0 / dof) : 0.0;
  c.prior_consistent = std::abs(c.prior_variance_factor - 1.0) <= c.prior_band;
  const double mm = static_cast<double>(m);
  c.tail_expected = 0.05 * mm;
  c.tail_z = mm > 0 ? (static_cast<double>(c.tail_count) - c.tail_expected) / std::sqrt(0.05 * 0.95 * mm) : 0.0;
  c.tail_consistent = std::abs(c.tail_z) <= 3.0;
  c.rejected = r.outliers.size();
  c.rejected_expected = kOutlierRate * static_cast<double>(s.size());
  c.rejected_consistent =
      static_cast<double>(c.rejected) <= c.rejected_expected + 3.0 * std::sqrt(c.rejected_expected) + 1.0;
  c.corr_robot1 = neighbour_correlation(s, r, w, 0);
  c.corr_robot2 = neighbour_correlation(s, r, w, 1);
  c.corr_limit = mm > 0 ? 3.0 / std::sqrt(3.0 * mm) : 0.0;
  c.pose_consistent = c.corr_robot1 <= c.corr_limit && c.corr_robot2 <= c.corr_limit;
  return c;
}

}  // namespace ovicut::calib
