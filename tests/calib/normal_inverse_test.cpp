// normal_inverse against Eigen's LDLT::solve(Identity), which it replaces:
// a pivoted, badly scaled normal matrix and a singular one (zero pivot).
#include <gtest/gtest.h>

#include <cmath>

#include "algo/calib/normal_inverse.hpp"

namespace ovicut::calib {
namespace {

TEST(CalibNormalInverse, IsWhatLdltSolveGives) {
  Mat18 A = Mat18::Zero();
  for (int i = 0; i < 18; ++i)
    for (int j = 0; j < 18; ++j) A(i, j) = std::sin(1.0 + 3.0 * i + 7.0 * j);
  Mat18 N = A * A.transpose() + Mat18::Identity();
  // Rotations in rad next to translations in mm: pivoting moves rows.
  for (int i = 0; i < 9; ++i) N.row(i) *= 1e3, N.col(i) *= 1e3;
  const Eigen::LDLT<Mat18> f(N);
  ASSERT_EQ(f.info(), Eigen::Success);
  bool pivoted = false;
  for (int k = 0; k < 18; ++k) pivoted = pivoted || f.transpositionsP().indices()(k) != k;
  EXPECT_TRUE(pivoted);
  const Mat18 ref = f.solve(Mat18::Identity());
  const Mat18 inv = normal_inverse(f);
  EXPECT_LT((inv - ref).norm(), 1e-12 * ref.norm());
  EXPECT_EQ(inv, inv.transpose());
}

TEST(CalibNormalInverse, ZeroPivotAsLdltSolve) {
  Mat18 N = Mat18::Identity() * 2.0;
  N(5, 5) = 0.0;  // singular: LDLT::solve takes D's pseudo-inverse there
  const Eigen::LDLT<Mat18> f(N);
  const Mat18 ref = f.solve(Mat18::Identity());
  const Mat18 inv = normal_inverse(f);
  EXPECT_TRUE(inv.allFinite());
  EXPECT_LT((inv - ref).norm(), 1e-15);
  EXPECT_EQ(inv(5, 5), 0.0);
}

}  // namespace
}  // namespace ovicut::calib
