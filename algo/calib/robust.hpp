#pragma once
// Method `robust` (spec calibration.md), the default.
//
// 1. Closed-form start (closed_form.hpp): no initial guess.
// 2. Levenberg-Marquardt on SO(3)^3 x R^9 (right-perturbation retraction),
//    every sample's 6-vector residual whitened by its covariance propagated
//    from the pose noise (residual_model.hpp), with a Cauchy loss, twice,
//    re-estimating the robust scale in between.
// 3. Outlier rejection: a sample whose whitened chi^2 exceeds the chi^2(6)
//    99.9 % quantile times the robust scale is rejected; plain weighted least
//    squares on the inliers; repeated until the inlier set is stable.
// 4. Degeneracy test on the inliers at the solution, uncertainty from the
//    inverse normal matrix scaled by the residual variance factor.
//
// Fixed memory, no heap allocation (a test proves it). Failure modes:
// TooFewSamples (fewer than kMinSamplesRobust samples, or inliers),
// TooManySamples (> kMaxSamples), InvalidOption (noise not > 0), Degenerate
// (message contains "degenerate"), NumericalFailure.
#include "algo/calib/types.hpp"

namespace ovicut::calib {

struct RobustOptions {
  NoiseModel noise;
  bool reject_outliers = true;
  double outlier_chi2 = 22.458;  // chi^2(6) quantile 0.999, in units of the robust scale
  double cauchy_c2 = 25.0;       // Cauchy loss scale on chi^2, same units
  int max_iterations = 50;       // per LM run
};

CalibOutcome solve_robust(SampleSpan samples, const RobustOptions& opt);

}  // namespace ovicut::calib
