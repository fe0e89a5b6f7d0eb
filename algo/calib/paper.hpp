#pragma once
// Method `paper`: the seed's section 2.2, reproduced faithfully.
//
// Rotations: minimise the penalty objective of Eq. (10)
//   g(V) = (1/n) sum_i [ mu1 ||E_i||^2 + mu2 ||R_X R_X^T - I||^2
//                        + mu3 ||R_Y R_Y^T - I||^2 + mu4 ||R_Z R_Z^T - I||^2 ],
//   E_i = R_A,i R_X R_B,i - R_Y R_C,i R_Z,  V = [R_X, R_Y, R_Z] (3 x 9, unconstrained)
// by SVRG with the Barzilai-Borwein-type step of Eq. (12): each epoch takes the
// full gradient at the snapshot, sets eta = ||dV||_F^2 / ||dV^T dG||_F (the
// published form; StepRule::BarzilaiBorwein: <dV,dV> / |<dV,dG>|), eta0 in the
// first epoch, then m variance-reduced stochastic steps. The gradient, derived
// correctly (Eq. 13 has index typos):
//   dg/dR_X = (2 mu1/n) sum R_A^T E_i R_B^T + 4 mu2 (R_X R_X^T - I) R_X
//   dg/dR_Y = -(2 mu1/n) sum E_i R_Z^T R_C^T + 4 mu3 (R_Y R_Y^T - I) R_Y
//   dg/dR_Z = -(2 mu1/n) sum R_C^T R_Y^T E_i + 4 mu4 (R_Z R_Z^T - I) R_Z
// Stop: ||grad||_F < tolerance at a snapshot (converged) or the epoch cap
// (not converged; the result still carries the estimate, the epoch count
// and the gradient norm).
// Then: nearest orthogonal matrices (U V^T), the 8 sign combinations of
// Eq. (17) kept where all three determinants are +1, translations by
// Eqs. (14)-(16) for each, the one with the smallest residual of Eq. (18),
// sum_i ||A_i X B_i - Y C_i Z||_F^2.
// The result's residuals and standard deviations are evaluated with the same
// noise model as `robust` (no outliers are rejected). Degenerate sets are
// refused as in robust. No heap allocation.
#include <cstdint>

#include "algo/calib/types.hpp"

namespace ovicut::calib {

enum class PaperInit : std::uint8_t { Identity, ClosedForm, Given };
enum class StepRule : std::uint8_t { Paper, BarzilaiBorwein };

struct PaperOptions {
  std::array<double, 4> mu{1, 1, 1, 1};
  int m = 3;                  // stochastic steps per epoch (update frequency)
  double eta0 = 0.1;          // step of the first epoch
  int max_iterations = 5000;  // epoch cap
  double tolerance = 1e-10;   // on ||grad g||_F
  PaperInit init = PaperInit::Identity;
  StepRule step = StepRule::Paper;
  std::uint64_t seed = 1;  // stochastic index sequence (deterministic)
  Mat3 given_RX = Mat3::Identity(), given_RY = Mat3::Identity(), given_RZ = Mat3::Identity();
  NoiseModel noise;  // only for the reported chi^2 and standard deviations
};

// V as three 3 x 3 blocks.
struct PaperV {
  Mat3 X, Y, Z;
};
double paper_objective(SampleSpan s, const PaperV& v, const std::array<double, 4>& mu);
PaperV paper_gradient(SampleSpan s, const PaperV& v, const std::array<double, 4>& mu);

std::size_t min_samples_paper(PaperInit init);

CalibOutcome solve_paper(SampleSpan samples, const PaperOptions& opt);

}  // namespace ovicut::calib
