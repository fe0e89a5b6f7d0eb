#include "algo/calib/robust.hpp"

#include <cmath>

#include "algo/calib/closed_form.hpp"
#include "algo/calib/noise_estimate.hpp"
#include "algo/calib/refine.hpp"

namespace ovicut::calib {

CalibOutcome solve_robust(SampleSpan s, const RobustOptions& opt) {
  const std::size_t n = s.size();
  if (n > kMaxSamples)
    return unexpected(make_error(CalibErrorCode::TooManySamples, "%zu samples, at most %zu", n, kMaxSamples));
  if (n < kMinSamplesRobust)
    return unexpected(make_error(CalibErrorCode::TooFewSamples, "%zu samples: method robust needs at least %zu", n,
                                 kMinSamplesRobust));
  if (!(opt.noise.rot_rad > 0) || !(opt.noise.trans_mm > 0))
    return unexpected(make_error(CalibErrorCode::InvalidOption, "the noise standard deviations must be > 0"));

  auto start = closed_form(s, {});
  if (!start) return unexpected(start.error());
  CalibResult res;
  res.method = Method::Robust;
  res.est = *start;

  JointOptions jo;
  jo.prior = opt.noise;
  jo.estimate_noise = opt.estimate_noise;
  jo.reject_outliers = opt.reject_outliers;
  jo.outlier_chi2 = opt.outlier_chi2;
  jo.huber_chi2 = opt.huber_chi2;
  jo.max_iterations = opt.max_iterations;
  Mask use{};
  const JointReport jr = refine_joint(s, jo, res.est, use);
  if (!jr.ok) return unexpected(make_error(CalibErrorCode::NumericalFailure, "covariance not positive definite"));
  if (jr.inliers < kMinInliers)
    return unexpected(make_error(CalibErrorCode::TooFewSamples,
                                 "only %zu of %zu samples are consistent (at least %zu needed)", jr.inliers, n,
                                 kMinInliers));
  res.iterations = jr.iterations;
  res.converged = jr.converged;
  auto fin = finish_result(s, use, jr.noise, res, &opt.noise);
  if (!fin) return unexpected(fin.error());
  NoiseLevels& nl = res.noise;
  nl.estimated = opt.estimate_noise;
  nl.rot_deg = rad2deg(jr.noise.rot_rad);
  nl.trans_mm = jr.noise.trans_mm;
  // A variance estimated with redundancy r has a relative standard deviation
  // of sqrt(2 / r), its square root half of that.
  nl.redundancy_rot = jr.redundancy_rot;
  nl.redundancy_trans = jr.redundancy_trans;
  nl.redundancy_orient = jr.redundancy_orient;
  nl.orient_deg = rad2deg(jr.noise.orient_rad);
  nl.orient_deg_std = jr.redundancy_orient > 0 ? nl.orient_deg / std::sqrt(2.0 * jr.redundancy_orient) : 0.0;
  nl.rot_deg_std = jr.redundancy_rot > 0 ? nl.rot_deg / std::sqrt(2.0 * jr.redundancy_rot) : 0.0;
  nl.trans_mm_std = jr.redundancy_trans > 0 ? nl.trans_mm / std::sqrt(2.0 * jr.redundancy_trans) : 0.0;
  nl.iterations = jr.iterations;
  return res;
}

}  // namespace ovicut::calib
