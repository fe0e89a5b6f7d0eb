#include "algo/calib/normal_inverse.hpp"

#include <cmath>
#include <limits>

namespace ovicut::calib {

Mat18 normal_inverse(const Eigen::LDLT<Mat18>& f) {
  const Mat18& LD = f.matrixLDLT();  // unit L below the diagonal, D on it
  // X = L^-1 (unit lower triangular) by forward substitution, column by column.
  Mat18 X = Mat18::Zero();
  for (int j = 0; j < 18; ++j) {
    X(j, j) = 1.0;
    for (int i = j + 1; i < 18; ++i) {
      double acc = 0;
      for (int k = j; k < i; ++k) acc += LD(i, k) * X(k, j);
      X(i, j) = -acc;
    }
  }
  double dinv[18];
  for (int k = 0; k < 18; ++k) {
    const double d = LD(k, k);
    dinv[k] = std::abs(d) > std::numeric_limits<double>::min() ? 1.0 / d : 0.0;
  }
  // Z = X^T D^+ X, lower triangle (X(k, a) = 0 for k < a), then mirrored.
  Mat18 Z;
  for (int b = 0; b < 18; ++b)
    for (int a = b; a < 18; ++a) {
      double acc = 0;
      for (int k = a; k < 18; ++k) acc += X(k, a) * dinv[k] * X(k, b);
      Z(a, b) = acc;
    }
  Z.triangularView<Eigen::StrictlyUpper>() = Z.transpose();
  // As a permutation matrix: products with Eigen's Transpositions object do
  // not mean P here.
  const Eigen::PermutationMatrix<18> P(f.transpositionsP());
  return P.transpose() * Z * P;
}

}  // namespace ovicut::calib
