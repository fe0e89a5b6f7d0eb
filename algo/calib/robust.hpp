#pragma once
// Method `robust` (spec calibration.md), the default.
//
// 1. Closed-form start (closed_form.hpp): no initial guess.
// 2. Joint refinement (noise_estimate.hpp): Levenberg-Marquardt on
//    SO(3)^3 x R^9 (right-perturbation retraction), every sample's 6-vector
//    residual whitened by its covariance propagated from the pose noise
//    (residual_model.hpp), Huber loss; the rotation and translation noise
//    of the poses estimated from the data at the same time (variance
//    components), the prior only a start.
// 3. Outlier rejection against the estimated noise: chi^2 above the
//    chi^2(6) 99.9 % quantile (0.1 % false rejections on clean data).
// 4. Degeneracy test on the inliers at the solution, uncertainty from the
//    inverse normal matrix scaled by the residual variance factor; the noise
//    estimates with their standard deviations.
//
// Fixed memory, no heap allocation (a test proves it). Failure modes:
// TooFewSamples (fewer than kMinSamplesRobust samples, or inliers),
// TooManySamples (> kMaxSamples), InvalidOption (noise not > 0), Degenerate
// (message contains "degenerate"), NumericalFailure.
#include "algo/calib/types.hpp"

namespace ovicut::calib {

struct RobustOptions {
  NoiseModel noise;            // the prior: the start of the estimate (or used as given)
  bool estimate_noise = true;  // false: weights from the prior, scaled up by the median chi^2 if too small
  bool reject_outliers = true;
  double outlier_chi2 = 22.458;  // chi^2(6) quantile 0.999, under the estimated noise
  double huber_chi2 = 12.592;    // chi^2(6) quantile 0.95: the Huber loss's corner
  int max_iterations = 80;       // joint iterations (one LM step and one variance update each)
};

CalibOutcome solve_robust(SampleSpan samples, const RobustOptions& opt);

}  // namespace ovicut::calib
