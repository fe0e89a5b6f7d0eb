// The joint solver's per-sample arithmetic (algo/calib/whitening.hpp)
// against plain dense Eigen: the inverse Cholesky factor, the whitened
// Jacobian with its zero block, the variance components' images and the
// lower-triangle rank-3 updates.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <vector>

#include "algo/calib/whitening.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

// A sample's covariance and Jacobian away from the solution (nonzero
// residual), as the solver sees them.
struct Linear {
  Vec6 r;
  Jac6x18 J;
  Mat6 cov;
};
Linear linear_of(const Sample& s, const Estimate& e) {
  Linear l;
  Mat6 Qr;
  sample_linearise(s, e, l.r, l.J, Qr);
  l.cov = Qr * 1e-6;
  l.cov.diagonal().tail<3>().array() += 0.03;
  l.cov.diagonal().head<3>().array() += 2e-7;
  return l;
}

std::vector<Linear> linears() {
  auto set = test::make_set(21, 12, 0.5, 1.0);
  EXPECT_TRUE(set);
  Vec18 off;
  for (int k = 0; k < 18; ++k) off(k) = (k < 9 ? 0.02 : 3.0) * std::cos(0.5 + k);
  const Estimate e = apply_step(set->truth, off);
  std::vector<Linear> out;
  for (const Sample& s : set->measured) out.push_back(linear_of(s, e));
  return out;
}

TEST(CalibWhitening, InverseCholeskyIsTheInverseOfEigensFactor) {
  for (const Linear& l : linears()) {
    Mat6 W;
    ASSERT_TRUE(inverse_cholesky(l.cov, W));
    const Eigen::LLT<Mat6> llt(l.cov);
    const Mat6 ref = llt.matrixL().solve(Mat6::Identity());
    EXPECT_LT((W - ref).norm(), 1e-12 * ref.norm()) << W << "\n\n" << ref;
    EXPECT_EQ(W.triangularView<Eigen::StrictlyUpper>().toDenseMatrix(), Mat6::Zero());
  }
}

TEST(CalibWhitening, InverseCholeskyRefusesWhatEigenRefuses) {
  Mat6 A = Mat6::Identity();
  A(4, 4) = -1e-9;  // indefinite
  Mat6 W;
  EXPECT_FALSE(inverse_cholesky(A, W));
  EXPECT_NE(Eigen::LLT<Mat6>(A).info(), Eigen::Success);
  Mat6 B = Mat6::Identity();
  B(2, 5) = B(5, 2) = 1.0;  // positive semi-definite, singular
  EXPECT_FALSE(inverse_cholesky(B, W));
  EXPECT_NE(Eigen::LLT<Mat6>(B).info(), Eigen::Success);
}

TEST(CalibWhitening, StructuredProductsMatchTheDenseOnes) {
  for (const Linear& l : linears()) {
    // The structure the fast paths rely on: no translation in the rotation rows.
    const bool rotation_rows_free_of_translation = l.J.topRightCorner<3, 9>().isZero(0.0);
    ASSERT_TRUE(rotation_rows_free_of_translation);
    Mat6 W;
    ASSERT_TRUE(inverse_cholesky(l.cov, W));
    const Mat18x6 Jt = whitened_jacobian_t(W, l.J);
    const Mat18x6 ref = (W * l.J).transpose();
    EXPECT_LT((Jt - ref).norm(), 1e-13 * ref.norm());
    const bool zero_block = Jt.bottomLeftCorner<9, 3>().isZero(0.0);
    EXPECT_TRUE(zero_block);
    Mat18x3 Ut, Uo;
    component_images(Jt, W, Ut, Uo);
    const Mat18x3 ref_t = ref * W.rightCols<3>(), ref_o = ref * W.leftCols<3>();
    EXPECT_LT((Ut - ref_t).norm(), 1e-13 * ref_t.norm());
    EXPECT_LT((Uo - ref_o).norm(), 1e-13 * ref_o.norm());
  }
}

TEST(CalibWhitening, RankUpdatesFillTheLowerTriangle) {
  const std::vector<Linear> ls = linears();
  Mat18 M = Mat18::Zero(), ref = Mat18::Zero();
  const Mat18 upper_marker = Mat18::Constant(7.0);
  M.triangularView<Eigen::StrictlyUpper>() = upper_marker;
  for (const Linear& l : ls) {
    Mat6 W;
    ASSERT_TRUE(inverse_cholesky(l.cov, W));
    const Mat18x6 Jt = whitened_jacobian_t(W, l.J);
    add_lower_rank3<9>(M, Jt.leftCols<3>(), 0.5);
    add_lower_rank3<18>(M, Jt.rightCols<3>(), 0.5);
    ref += 0.5 * Jt * Jt.transpose();
  }
  const Mat18 lower = M.triangularView<Eigen::Lower>();
  const Mat18 ref_lower = ref.triangularView<Eigen::Lower>();
  EXPECT_LT((lower - ref_lower).norm(), 1e-13 * ref.norm());
  // The upper triangle is not touched (the caller mirrors the lower one).
  const Mat18 upper = M.triangularView<Eigen::StrictlyUpper>();
  EXPECT_EQ(upper, Mat18(upper_marker.triangularView<Eigen::StrictlyUpper>()));
}

}  // namespace
}  // namespace ovicut::calib
