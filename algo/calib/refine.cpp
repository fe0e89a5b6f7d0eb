#include "algo/calib/refine.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "algo/calib/closed_form.hpp"
#include "algo/calib/normal_inverse.hpp"
#include "algo/calib/whitening.hpp"

namespace ovicut::calib {
namespace {

// Covariance of a sample's residual under nm from its rotation part Q_r
// (as sample_covariance), and its inverse Cholesky factor.
bool whitening_of(const Mat6& Qr, const NoiseModel& nm, Mat6& W) {
  Mat6 cov = Qr * (nm.rot_rad * nm.rot_rad);
  cov.diagonal().tail<3>().array() += 3.0 * nm.trans_mm * nm.trans_mm;
  cov.diagonal().head<3>().array() += nm.orient_rad * nm.orient_rad;
  return inverse_cholesky(cov, W);
}

}  // namespace

Expected<void, CalibError> finish_result(SampleSpan s, const Mask& use, const NoiseModel& nm, CalibResult& r,
                                         const NoiseModel* prior) {
  const Estimate& e = r.est;
  std::size_t nin = 0;
  for (std::size_t i = 0; i < s.size(); ++i) nin += use[i] ? 1 : 0;
  const Identifiability id = identifiability(s, std::span<const bool>(use.data(), s.size()), e);
  if (!(id.rot_min_eig >= kDegenerateEig) || !(id.trans_min_eig >= kDegenerateEig))
    return unexpected(make_error(CalibErrorCode::Degenerate,
                                 "degenerate sample set: the samples do not determine X, Y, Z (too little rotation "
                                 "diversity; weakest rotation direction %.2e, translation %.2e, need >= %.0e)",
                                 id.rot_min_eig, id.trans_min_eig, kDegenerateEig));

  r.residuals.clear();
  r.outliers.clear();
  double sr = 0, st = 0, chi2_sum = 0, prior_chi2_sum = 0;
  bool prior_ok = true;
  // One pass: every sample's residual and chi^2, the inliers' normal matrix
  // J^T P J (lower triangle, mirrored below).
  Mat18 N = Mat18::Zero();
  Vec6 raw;
  Jac6x18 J;
  Mat6 Qr, W;
  for (std::size_t i = 0; i < s.size(); ++i) {
    sample_linearise(s[i], e, raw, J, Qr);
    const bool whitened = whitening_of(Qr, nm, W);
    if (!whitened && use[i])
      return unexpected(make_error(CalibErrorCode::NumericalFailure, "covariance not positive definite"));
    SampleResidual sr_i;
    sr_i.rot_deg = rad2deg(raw.head<3>().norm());
    sr_i.trans_mm = raw.tail<3>().norm();
    sr_i.chi2 = whitened ? (W * raw).squaredNorm() : raw.squaredNorm();  // an outlier's: unweighted if need be
    sr_i.outlier = !use[i];
    r.residuals.push_back(sr_i);
    if (!use[i]) {
      r.outliers.push_back(static_cast<std::uint16_t>(i));
      continue;
    }
    const Mat18x6 Jt = whitened_jacobian_t(W, J);
    add_lower_rank3<9>(N, Jt.leftCols<3>(), 1.0);
    add_lower_rank3<18>(N, Jt.rightCols<3>(), 1.0);
    if (prior) {
      prior_ok = prior_ok && whitening_of(Qr, *prior, W);
      if (prior_ok) prior_chi2_sum += (W * raw).squaredNorm();
    }
    sr += sr_i.rot_deg * sr_i.rot_deg;
    st += sr_i.trans_mm * sr_i.trans_mm;
    chi2_sum += sr_i.chi2;
  }
  N.triangularView<Eigen::StrictlyUpper>() = N.transpose();
  r.samples_used = nin;
  r.rms_rot_deg = std::sqrt(sr / static_cast<double>(nin));
  r.rms_trans_mm = std::sqrt(st / static_cast<double>(nin));
  const double dof = 6.0 * static_cast<double>(nin) - 18.0;
  r.variance_factor = dof > 0 ? chi2_sum / dof : 0.0;
  r.noise = NoiseLevels{};
  r.noise.rot_deg = rad2deg(nm.rot_rad);
  r.noise.orient_deg = rad2deg(nm.orient_rad);
  r.noise.trans_mm = nm.trans_mm;
  r.noise.prior_variance_factor = r.variance_factor;
  if (prior) r.noise.prior_variance_factor = !prior_ok ? NAN : (dof > 0 ? prior_chi2_sum / dof : 0.0);
  Eigen::LDLT<Mat18> ldlt(N);
  const Mat18 cov = normal_inverse(ldlt) * r.variance_factor;
  if (ldlt.info() != Eigen::Success || !cov.allFinite())
    return unexpected(make_error(CalibErrorCode::Degenerate, "degenerate sample set: the normal matrix is singular"));
  PoseStd* out[3] = {&r.std_X, &r.std_Y, &r.std_Z};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) {
      out[k]->rot_deg(a) = rad2deg(std::sqrt(std::max(0.0, cov(3 * k + a, 3 * k + a))));
      out[k]->trans_mm(a) = std::sqrt(std::max(0.0, cov(9 + 3 * k + a, 9 + 3 * k + a)));
    }
  return {};
}

}  // namespace ovicut::calib
