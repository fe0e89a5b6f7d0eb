#pragma once
// The result's statistics, shared by `robust` and by `paper` (whose
// estimate is only evaluated here, not refined). Internal to algo/calib.
#include <array>

#include "algo/calib/residual_model.hpp"
#include "algo/calib/types.hpp"

namespace ovicut::calib {

using Mask = std::array<bool, kMaxSamples>;
using Chi2 = std::array<double, kMaxSamples>;

// Fills residuals, rms, standard deviations and variance factor of r for the
// estimate r.est, the inliers `use`, and the outlier list. Returns an error
// if the set is degenerate at the estimate. prior, if given: the noise
// levels' prior_variance_factor is the inliers' chi^2 under it / (6 m - 18)
// (NaN if a covariance under it is not positive definite), in the same pass.
Expected<void, CalibError> finish_result(SampleSpan s, const Mask& use, const NoiseModel& nm, CalibResult& r,
                                         const NoiseModel* prior = nullptr);

}  // namespace ovicut::calib
