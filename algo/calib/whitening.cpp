#include "algo/calib/whitening.hpp"

#include <cmath>

namespace ovicut::calib {

bool inverse_cholesky(const Mat6& cov, Mat6& W) {
  // cov = U D U^T (U unit lower triangular), then W = D^-1/2 U^-1: the same
  // W as from L = U D^1/2, with only a division on the factorisation's
  // critical path (the six square roots are independent of each other).
  // Fixed-length loops unrolled in full: Eigen's general solvers cost more
  // than the whole product at this size, and so do loop counters.
  double u[6][6];   // u[i][k] = U(i, k), k < i
  double ud[6][6];  // U(i, k) d_k, the pivots' numerators
  double dinv[6];
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) {
#pragma GCC unroll 6
    for (int i = k; i < 6; ++i) {
      double a = cov(i, k);
#pragma GCC unroll 6
      for (int c = 0; c < k; ++c) a -= u[i][c] * ud[k][c];
      ud[i][k] = a;
    }
    if (ud[k][k] <= 0) return false;  // as Eigen::LLT: not positive definite (NaN passes on)
    dinv[k] = 1.0 / ud[k][k];
#pragma GCC unroll 6
    for (int i = k + 1; i < 6; ++i) u[i][k] = ud[i][k] * dinv[k];
  }
  double scale[6];
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) scale[i] = std::sqrt(dinv[i]);
    // Column j of U^-1 by forward substitution, row i scaled by d_i^-1/2.
#pragma GCC unroll 6
  for (int j = 0; j < 6; ++j) {
    double x[6];
    x[j] = 1.0;
#pragma GCC unroll 6
    for (int i = 0; i < j; ++i) W(i, j) = 0.0;
    W(j, j) = scale[j];
#pragma GCC unroll 6
    for (int i = j + 1; i < 6; ++i) {
      double acc = 0;
#pragma GCC unroll 6
      for (int k = j; k < i; ++k) acc += u[i][k] * x[k];
      x[i] = -acc;
      W(i, j) = x[i] * scale[i];
    }
  }
  return true;
}

Mat18x6 whitened_jacobian_t(const Mat6& W, const Jac6x18& J) {
  // Column k of (W J)^T = sum over m <= k of W(k, m) J^T's column m: whole
  // columns (packets) at a time; J's rotation rows (m < 3) only on the first
  // nine entries.
  const Mat18x6 Jt_raw = J.transpose();
  Mat18x6 Jt;
  Jt.bottomLeftCorner<9, 3>().setZero();
  for (int k = 0; k < 3; ++k) {
    Jt.col(k).head<9>() = W(k, 0) * Jt_raw.col(0).head<9>();
    for (int m = 1; m <= k; ++m) Jt.col(k).head<9>() += W(k, m) * Jt_raw.col(m).head<9>();
  }
  for (int k = 3; k < 6; ++k) {
    Jt.col(k) = W(k, 3) * Jt_raw.col(3);
    for (int m = 4; m <= k; ++m) Jt.col(k) += W(k, m) * Jt_raw.col(m);
    for (int m = 0; m < 3; ++m) Jt.col(k).head<9>() += W(k, m) * Jt_raw.col(m).head<9>();
  }
  return Jt;
}

void component_images(const Mat18x6& Jt, const Mat6& W, Mat18x3& Ut, Mat18x3& Uo) {
  // Column j of J_w^T W S: the sum over m >= j of W(m, j) J_w^T's column m
  // (W lower triangular), whole columns at a time.
  for (int j = 0; j < 3; ++j) {
    Ut.col(j) = W(3 + j, 3 + j) * Jt.col(3 + j);
    for (int m = j + 1; m < 3; ++m) Ut.col(j) += W(3 + m, 3 + j) * Jt.col(3 + m);
  }
  for (int j = 0; j < 3; ++j) {
    Uo.col(j) = W(3, j) * Jt.col(3);
    for (int m = 4; m < 6; ++m) Uo.col(j) += W(m, j) * Jt.col(m);
    for (int m = j; m < 3; ++m) Uo.col(j).head<9>() += W(m, j) * Jt.col(m).head<9>();  // rows 9-17 zero
  }
}

}  // namespace ovicut::calib
