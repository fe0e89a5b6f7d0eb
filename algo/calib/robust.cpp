#include "algo/calib/robust.hpp"

#include <cmath>

#include "algo/calib/closed_form.hpp"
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

  Mask use{};
  for (std::size_t i = 0; i < n; ++i) use[i] = true;
  Chi2 chi2{};
  int iters = 0;
  bool converged = false;
  const NoiseModel& nm = opt.noise;

  if (opt.reject_outliers) {
    // Robust passes: the loss scale comes from the current estimate; when
    // outliers spoilt the start, the scale shrinks after the first pass and
    // a second pass with the sharper loss follows.
    double prev_s2 = INFINITY;
    for (int pass = 0; pass < 3; ++pass) {
      if (!all_chi2(s, res.est, nm, chi2))
        return unexpected(make_error(CalibErrorCode::NumericalFailure, "covariance not positive definite"));
      const double s2 = robust_scale(s, use, chi2);
      if (s2 > 0.5 * prev_s2) break;
      prev_s2 = s2;
      const LmReport lm = refine_lm(s, use, nm, opt.cauchy_c2 * s2, opt.max_iterations, res.est);
      iters += lm.iterations;
      if (!lm.ok) return unexpected(make_error(CalibErrorCode::NumericalFailure, "refinement failed"));
    }
  }
  Mask all{};
  for (std::size_t i = 0; i < n; ++i) all[i] = true;
  for (int round = 0; round < 4; ++round) {
    if (opt.reject_outliers) {
      if (!all_chi2(s, res.est, nm, chi2))
        return unexpected(make_error(CalibErrorCode::NumericalFailure, "covariance not positive definite"));
      const double s2 = robust_scale(s, round == 0 ? all : use, chi2);
      Mask next{};
      std::size_t nin = 0;
      for (std::size_t i = 0; i < n; ++i) {
        next[i] = chi2[i] <= opt.outlier_chi2 * s2;
        nin += next[i] ? 1 : 0;
      }
      if (nin < kMinInliers)
        return unexpected(make_error(CalibErrorCode::TooFewSamples,
                                     "only %zu of %zu samples are consistent (at least %zu needed)", nin, n,
                                     kMinInliers));
      if (round > 0 && next == use) break;
      use = next;
    }
    const LmReport lm = refine_lm(s, use, nm, 0.0, opt.max_iterations, res.est);
    iters += lm.iterations;
    converged = lm.converged;
    if (!lm.ok) return unexpected(make_error(CalibErrorCode::NumericalFailure, "refinement failed"));
    if (!opt.reject_outliers) break;
  }
  res.iterations = iters;
  res.converged = converged;
  auto fin = finish_result(s, use, nm, res);
  if (!fin) return unexpected(fin.error());
  return res;
}

}  // namespace ovicut::calib
