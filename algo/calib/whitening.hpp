#pragma once
// The joint solver's per-sample arithmetic (noise_estimate.cpp), shaped by
// the sizes and zero blocks of the residual model: a 6 x 6 inverse Cholesky
// factor, the whitened Jacobian, and rank-3 updates of the lower triangle of
// 18 x 18 sums. Internal to algo/calib.
#include "algo/calib/residual_model.hpp"

namespace ovicut::calib {

using Mat18x3 = Eigen::Matrix<double, 18, 3>;
using Mat18x6 = Eigen::Matrix<double, 18, 6>;

// W = L^-1 with L L^T = cov (L lower triangular): whitening is then a
// product. False if cov is not positive definite (a pivot <= 0), as
// Eigen::LLT decides it.
bool inverse_cholesky(const Mat6& cov, Mat6& W);

// (W J)^T for a lower-triangular W and a residual Jacobian J whose rotation
// rows (0-2) are zero in the translation columns (9-17): the rotation
// residual does not depend on the translations (residual_model.hpp). Rows
// 9-17 of the result's columns 0-2 are then exactly zero.
Mat18x6 whitened_jacobian_t(const Mat6& W, const Jac6x18& J);

// The images U = J_w^T Y of the variance components' selections, Y = W S:
// Ut for the translation rows (S_t = columns 3-5 of the identity), Uo for
// the orientation rows (0-2). Jt = J_w^T as whitened_jacobian_t gives it;
// W lower triangular (Y_t zero in its rotation rows).
void component_images(const Mat18x6& Jt, const Mat6& W, Mat18x3& Ut, Mat18x3& Uo);

// The lower triangle of M's leading n x n block += s U U^T, U's first n rows.
// M's upper triangle is left alone (symmetrised once after the sums). n is a
// template argument so that the loop bounds are constants.
template <int n, typename Derived>
void add_lower_rank3(Mat18& M, const Eigen::MatrixBase<Derived>& U, double s) {
  static_assert(Derived::RowsAtCompileTime == 18 && Derived::ColsAtCompileTime == 3 && n <= 18);
  for (int j = 0; j < n; ++j) {
    const double a0 = s * U(j, 0), a1 = s * U(j, 1), a2 = s * U(j, 2);
    double* m = M.col(j).data();
    for (int i = j; i < n; ++i) m[i] += U(i, 0) * a0 + U(i, 1) * a1 + U(i, 2) * a2;
  }
}

}  // namespace ovicut::calib
