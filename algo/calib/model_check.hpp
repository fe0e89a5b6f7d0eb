#pragma once
// Is the fitted noise model consistent with the residuals? (docs/calibration.md,
// "model errors seen, not hidden"). After `robust` estimated the noise, the
// overall variance factor is 1 by construction, so the checks look at what
// the estimate cannot absorb:
// - the prior: the chi^2 of the inliers under the prior noise against its
//   95 % band (dof = 6 n - 18): says the configured noise is wrong;
// - the tail: inliers with chi^2 above the chi^2(6) 95 % quantile, observed
//   against 5 % (binomial z); heavy tails mean non-Gaussian errors;
// - the rejections: outliers against the 0.1 % the threshold gives on
//   clean data (Poisson, 3 sigma);
// - the pose: the correlation of each inlier's whitened residual with that of
//   the inlier nearest in robot 1's flange pose (A), and in robot 2's (C).
//   White noise gives ~0 (standard deviation ~ 1/sqrt(3 n)); a kinematic
//   error of a robot, a smooth function of its pose, repeats at neighbouring
//   poses and shows as a positive correlation for that robot.
// O(n^2) in the neighbour search: for the report, not inside the solver.
#include "algo/calib/types.hpp"

namespace ovicut::calib {

struct ModelCheck {
  double prior_variance_factor = 0, prior_band = 0;  // consistent if |f - 1| <= band
  bool prior_consistent = true;
  std::size_t tail_count = 0;
  double tail_expected = 0, tail_z = 0;
  bool tail_consistent = true;  // |z| <= 3
  std::size_t rejected = 0;
  double rejected_expected = 0;
  bool rejected_consistent = true;
  double corr_robot1 = 0, corr_robot2 = 0, corr_limit = 0;  // consistent if both <= limit (3 sigma)
  bool pose_consistent = true;
  // the fitted model explains the residuals (the prior aside)
  [[nodiscard]] bool consistent() const { return tail_consistent && rejected_consistent && pose_consistent; }
};

// At r.est with the noise r was computed with (r.noise).
ModelCheck check_model(SampleSpan s, const CalibResult& r);

}  // namespace ovicut::calib
