#pragma once
// Calibration of the two robots, AXB = YCZ (spec calibration.md, cell.md):
// the data types shared by both solvers. Pure computation, fixed memory.
//
// A sample is one triple (A_i, B_i, C_i): A = {O1}->{E1} (scanning robot's
// flange), B = {S}->{T} (target as the scanner measures it), C = {O2}->{E2}
// (cutting robot's flange). The unknowns are X = {E1}->{S}, Y = {O1}->{O2},
// Z = {E2}->{T}. Millimetres and radians inside; the result's residuals and
// standard deviations are given in degrees and mm as the files want them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "algo/base/expected.hpp"
#include "algo/base/fixed_vector.hpp"
#include "algo/base/pose.hpp"

namespace ovicut::calib {

// Compile-time capacity: every buffer of both solvers is sized by it.
inline constexpr std::size_t kMaxSamples = 512;

// Fewest samples each method accepts. The robust closed-form start solves a
// 9-parameter Kronecker system whose W part needs the C rotations to span 9
// dimensions: 10 samples. The paper's translation solve (Eqs. 14-16) has 9
// unknowns and 3 equations per sample: 3 samples (from identity).
inline constexpr std::size_t kMinSamplesRobust = 10;
inline constexpr std::size_t kMinSamplesPaperIdentity = 3;
// After outlier rejection the refinement needs fewer: 6 samples give 36
// equations for the 18 unknowns (the degeneracy test still applies).
inline constexpr std::size_t kMinInliers = 6;

struct Sample {
  Pose A, B, C;
};
using SampleSet = FixedVector<Sample, kMaxSamples>;
using SampleSpan = std::span<const Sample>;

// Per-axis standard deviation of each measured pose (A, B and C alike):
// measured = true * exp(rotation vector with this std per component), and
// translation off by this std per axis (spec interfaces.md).
// orient_rad (0 in the spec's model): an orientation error of the residual
// itself, not carried through the lever arms into the translation; the
// variance-component estimate uses it to absorb orientation errors that are
// not pose noise (kinematic error of real robots), docs/calibration.md.
struct NoiseModel {
  double rot_rad = deg2rad(0.05);
  double trans_mm = 0.1;
  double orient_rad = 0.0;
};

struct Estimate {
  Pose X, Y, Z;
};

enum class Method : std::uint8_t { Robust, Paper };

// One sample's residual at the final estimate. rot_deg is the angle of
// R(AXB)^T R(YCZ), trans_mm is |t(YCZ) - t(AXB)| (in {O1}); chi2 is the
// squared residual whitened by its covariance propagated from the noise model.
struct SampleResidual {
  double rot_deg = 0;
  double trans_mm = 0;
  double chi2 = 0;
  bool outlier = false;
};

// Standard deviation of each component of the rotation error vector
// (log(R_true^T R_est), degrees) and of each translation component (mm).
struct PoseStd {
  Vec3 rot_deg = Vec3::Zero();
  Vec3 trans_mm = Vec3::Zero();
};

// The noise levels of the measured poses estimated from the data with X, Y,
// Z (variance-component estimation, noise_estimate.hpp): per-pose standard
// deviations as NoiseModel defines them, each with its own standard
// deviation (from its redundancy share, sigma / sqrt(2 r_k)). `estimated`
// false: the prior was used as given (method paper, or the option off).
struct NoiseLevels {
  bool estimated = false;
  double rot_deg = 0, trans_mm = 0;
  double rot_deg_std = 0, trans_mm_std = 0;
  double orient_deg = 0, orient_deg_std = 0;                               // NoiseModel::orient_rad, in degrees
  double redundancy_rot = 0, redundancy_trans = 0, redundancy_orient = 0;  // r_k, summing to 6 n_inliers - 18
  int iterations = 0;  // joint iterations until X, Y, Z and the noise settled
  // Sum of chi^2 under the prior noise over the inliers / (6 n - 18): 1 when
  // the prior is right; its 95 % band is 1 +- 1.96 sqrt(2 / dof).
  double prior_variance_factor = 0;
};

struct CalibResult {
  Method method = Method::Robust;
  Estimate est;
  FixedVector<SampleResidual, kMaxSamples> residuals;  // one per input sample, input order
  FixedVector<std::uint16_t, kMaxSamples> outliers;    // indices of rejected samples, ascending
  std::size_t samples_used = 0;                        // inliers
  double rms_rot_deg = 0;                              // over the inliers
  double rms_trans_mm = 0;
  PoseStd std_X, std_Y, std_Z;
  double variance_factor = 0;  // sum chi2 / (6 n_inliers - 18): 1 when the noise model is right
  NoiseLevels noise;           // the noise model the weights, chi2 and standard deviations use
  // iteration info: LM iterations (robust) or SVRG epochs (paper)
  bool converged = false;
  int iterations = 0;
  double gradient_norm = 0;  // paper: ||grad g||_F at the last snapshot
  double objective = 0;      // paper: g(V) of Eq. (10) at the last snapshot
};

enum class CalibErrorCode : std::uint8_t {
  TooFewSamples,
  TooManySamples,
  Degenerate,
  InvalidOption,
  NumericalFailure,
};

// An error as a value with a fixed-size message (no allocation on failure).
struct CalibError {
  CalibErrorCode code = CalibErrorCode::NumericalFailure;
  std::array<char, 224> text{};
  [[nodiscard]] std::string_view message() const { return std::string_view(text.data()); }
};

// printf-style constructor of a CalibError (truncates silently).
CalibError make_error(CalibErrorCode code, const char* fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

using CalibOutcome = Expected<CalibResult, CalibError>;

}  // namespace ovicut::calib
