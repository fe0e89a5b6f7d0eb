#pragma once
// Weighted Gauss-Newton / Levenberg-Marquardt refinement and the result's
// statistics, shared by `robust` and by `paper` (whose estimate is only
// evaluated here, not refined). Internal to algo/calib.
#include <array>

#include "algo/calib/residual_model.hpp"
#include "algo/calib/types.hpp"

namespace ovicut::calib {

using Mask = std::array<bool, kMaxSamples>;
using Chi2 = std::array<double, kMaxSamples>;

// Whitened chi^2 of every sample (used or not) at e. False if a covariance
// is not positive definite.
bool all_chi2(SampleSpan s, const Estimate& e, const NoiseModel& nm, Chi2& chi2);

// Robust scale (>= 1): median chi^2 of the masked samples / median of chi^2(6).
double robust_scale(SampleSpan s, const Mask& use, const Chi2& chi2);

struct LmReport {
  int iterations = 0;
  bool converged = false;
  bool ok = true;
};
// Minimises sum rho(chi^2_i) over the masked samples; c2 <= 0: plain least
// squares, else the Cauchy loss c2 log(1 + chi^2 / c2).
LmReport refine_lm(SampleSpan s, const Mask& use, const NoiseModel& nm, double c2, int max_iter, Estimate& e);

// Fills residuals, rms, standard deviations and variance factor of r for the
// estimate r.est, the inliers `use`, and the outlier list. Returns an error
// if the set is degenerate at the estimate.
Expected<void, CalibError> finish_result(SampleSpan s, const Mask& use, const NoiseModel& nm, CalibResult& r);

}  // namespace ovicut::calib
