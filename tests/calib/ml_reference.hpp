#pragma once
// The maximum-likelihood estimate of spec calibration.md (benchmark-only
// reference): X, Y, Z and every true pose A_i, C_i are the unknowns (the true
// B_i follows from AXB = YCZ), each measured pose deviates from its true pose
// by the known noise; Levenberg-Marquardt on the errors-in-variables least
// squares with the per-sample unknowns eliminated by the Schur complement,
// numeric Jacobians. Allocates; not for the cell.
#include "algo/calib/types.hpp"

namespace ovicut::calib {

struct MlReport {
  Estimate est;
  int iterations = 0;
  double cost = 0;
};
MlReport ml_reference(SampleSpan measured, const Estimate& start, const NoiseModel& nm, int max_iter = 30);

}  // namespace ovicut::calib
