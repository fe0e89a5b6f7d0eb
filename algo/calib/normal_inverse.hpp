#pragma once
// The inverse of the 18 x 18 normal matrix from its Eigen LDLT factors (the
// redundancy shares and the uncertainty need all of it). Internal to
// algo/calib.
#include <Eigen/Cholesky>

#include "algo/calib/residual_model.hpp"

namespace ovicut::calib {

// N^-1 = P^T L^-T D^+ L^-1 P for N = P^T L D L^T P, D^+ as LDLT::solve
// takes it (zero where |d| is not above the smallest normal double): the
// matrix LDLT::solve(Identity) gives, in a third of the operations (no
// blocked solve with 18 right-hand sides). Exactly symmetric.
Mat18 normal_inverse(const Eigen::LDLT<Mat18>& f);

}  // namespace ovicut::calib
