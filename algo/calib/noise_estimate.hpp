#pragma once
// X, Y, Z and the noise levels of the measured poses, estimated together
// (method `robust`; docs/calibration.md, "Noise levels from the data").
//
// The covariance of a sample's residual is linear in three variances (see
// residual_model.hpp): cov_i = s_r^2 Q_r,i + 3 s_t^2 diag(0,0,0,1,1,1) +
// s_o^2 diag(1,1,1,0,0,0): the poses' rotation noise (through the lever
// arms), their translation noise, and an orientation error of the residual
// that does not reach the translation (model error). All three
// are estimated by Foerstner's iterative variance-component estimation
// (equivalent at convergence to restricted maximum likelihood):
//   s_k^2 <- s_k^2 * (r^T P C_k P r) / r_k,  r_k = tr((P - P J N^-1 J^T P) C_k),
// where C_k is component k's part of the covariance, P its inverse, N the
// normal matrix; the redundancy shares r_k sum to 6 n - 18. Each iteration
// takes one Levenberg-Marquardt step on X, Y, Z (weights frozen during the
// step) and one variance update, so both settle together. The update moves
// every component (a small share is no reason to freeze one whose start is
// far too small), by at most 100x; a minor one (under 20 % of the
// redundancy) that shrinks takes the squared ratio, and one under 5 % that
// still shrinks after the warm-up is dropped to its floor: the same fixed
// point in fewer iterations (docs/calibration.md, "The update in practice").
//
// Outliers are judged against the estimated scale: the first iteration
// scales the prior by the median chi^2 (a 50 % breakdown start whatever the
// prior), then every iteration a sample with chi^2 > outlier_chi2 under the
// current noise estimate is left out of the fit and of the variance
// estimate (and may come back later). Samples between huber_chi2 and the
// threshold are down-weighted by the Huber loss on sqrt(chi^2).
#include "algo/calib/refine.hpp"
#include "algo/calib/types.hpp"

namespace ovicut::calib {

struct JointOptions {
  NoiseModel prior;
  bool estimate_noise = true;  // false: the prior as given (scale floored at 1 as before)
  bool reject_outliers = true;
  double outlier_chi2 = 22.458;  // chi^2(6) quantile 0.999: 0.1 % false rejections on clean data
  double huber_chi2 = 12.592;    // chi^2(6) quantile 0.95: Huber corner, 5 % of clean samples down-weighted
  int max_iterations = 80;
  int warmup_iterations = 6;  // no rejection before: the noise estimate moves first
  int mask_iterations = 40;   // after this many, the inlier set is frozen (no flip-flop at the threshold)
};

struct JointReport {
  NoiseModel noise;  // the estimate (or the prior, scaled, when not estimated)
  double redundancy_rot = 0, redundancy_trans = 0, redundancy_orient = 0;
  int iterations = 0;
  bool converged = false;
  bool ok = true;           // false: a covariance was not positive definite
  std::size_t inliers = 0;  // < kMinInliers: too few consistent samples
};

// Refines e in place from its start; `use` receives the inliers.
JointReport refine_joint(SampleSpan s, const JointOptions& o, Estimate& e, Mask& use);

}  // namespace ovicut::calib
