#include "algo/calib/refine.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "algo/calib/closed_form.hpp"

namespace ovicut::calib {
namespace {

struct Normal {
  Mat18 H;
  Vec18 g;
  double cost;
  bool ok;
};

// Cholesky factors of the samples' covariances, evaluated once per LM run at
// its start (the weights are frozen during a run, so the weighted problem is
// a fixed least squares and Gauss-Newton converges fast). 147 kB: solver
// stack, no heap.
using Factors = std::array<Mat6, kMaxSamples>;

bool factorise(SampleSpan s, const Mask& use, const Estimate& ce, const NoiseModel& nm, Factors& L) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    Eigen::LLT<Mat6> llt(sample_covariance(s[i], ce, nm));
    if (llt.info() != Eigen::Success) return false;
    L[i] = llt.matrixL();
  }
  return true;
}

void accumulate(SampleSpan s, const Mask& use, const Estimate& e, const Factors& L, double c2, Normal& out) {
  out.H.setZero();
  out.g.setZero();
  out.cost = 0;
  out.ok = true;
  Vec6 r;
  Jac6x18 J;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    sample_residual_jacobian(s[i], e, r, J);
    L[i].triangularView<Eigen::Lower>().solveInPlace(r);
    L[i].triangularView<Eigen::Lower>().solveInPlace(J);
    const double chi2 = r.squaredNorm();
    const double w = c2 > 0 ? 1.0 / (1.0 + chi2 / c2) : 1.0;
    out.cost += c2 > 0 ? c2 * std::log1p(chi2 / c2) : chi2;
    out.H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose(), w);
    out.g.noalias() += w * (J.transpose() * r);
  }
  out.H.triangularView<Eigen::StrictlyUpper>() = out.H.transpose();
}

}  // namespace

double prior_variance_factor(SampleSpan s, const Mask& use, const Estimate& e, const NoiseModel& prior) {
  double sum = 0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    Vec6 r = sample_residual(s[i], e);
    if (!whiten(sample_covariance(s[i], e, prior), r, nullptr)) return NAN;
    sum += r.squaredNorm();
    ++m;
  }
  const double dof = 6.0 * static_cast<double>(m) - 18.0;
  return dof > 0 ? sum / dof : 0.0;
}

Expected<void, CalibError> finish_result(SampleSpan s, const Mask& use, const NoiseModel& nm, CalibResult& r) {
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
  double sr = 0, st = 0, chi2_sum = 0;
  Normal N;
  {
    Factors L;
    if (!factorise(s, use, e, nm, L))
      return unexpected(make_error(CalibErrorCode::NumericalFailure, "covariance not positive definite"));
    accumulate(s, use, e, L, 0.0, N);
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec6 raw = sample_residual(s[i], e);
    Vec6 w = raw;
    whiten(sample_covariance(s[i], e, nm), w, nullptr);
    SampleResidual sr_i;
    sr_i.rot_deg = rad2deg(raw.head<3>().norm());
    sr_i.trans_mm = raw.tail<3>().norm();
    sr_i.chi2 = w.squaredNorm();
    sr_i.outlier = !use[i];
    r.residuals.push_back(sr_i);
    if (!use[i]) {
      r.outliers.push_back(static_cast<std::uint16_t>(i));
      continue;
    }
    sr += sr_i.rot_deg * sr_i.rot_deg;
    st += sr_i.trans_mm * sr_i.trans_mm;
    chi2_sum += sr_i.chi2;
  }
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
  Eigen::LDLT<Mat18> ldlt(N.H);
  const Mat18 cov = ldlt.solve(Mat18::Identity()) * r.variance_factor;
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
