// The residual model: SO(3) helpers, the Jacobian against finite
// differences, the propagated covariance against Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algo/calib/residual_model.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

// The truth moved by a fixed step, `rot` rad in the rotations and 3 mm in the
// translations, in a pattern set by the wave and its phase: evaluated away
// from the solution, the residuals are not zero.
Estimate moved_truth(const Estimate& truth, double rot, bool sine, double phase) {
  Vec18 off;
  for (int k = 0; k < 18; ++k) off(k) = (k < 9 ? rot : 3.0) * (sine ? std::sin(phase + k) : std::cos(phase + k));
  return apply_step(truth, off);
}

TEST(CalibSo3, ExpLogRoundTrip) {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 200; ++k) {
    Vec3 w(U(g), U(g), U(g));
    w *= (k % 4 == 0 ? 1e-9 : (k % 4 == 1 ? 3.1 / w.norm() : 1.0));
    const Mat3 R = so3_exp(w);
    EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0, 1e-14);
    EXPECT_NEAR(R.determinant(), 1, 1e-14);
    EXPECT_NEAR((so3_log(R) - w).norm(), 0, 1e-9 * std::max(1.0, w.norm())) << k;
  }
}

TEST(CalibSo3, JrInvIsInverseRightJacobian) {
  const Vec3 t(0.3, -0.5, 0.9), d(1e-6, -2e-6, 0.5e-6);
  const Vec3 lhs = so3_log(so3_exp(t) * so3_exp(d));
  EXPECT_NEAR((lhs - (t + jr_inv(t) * d)).norm(), 0, 1e-11);
}

// The solver's one-pass linearisation is the three separate functions.
TEST(CalibResidual, LinearisationMatchesTheSeparateFunctions) {
  auto set = test::make_set(12, 12, 0.5, 1.0);
  ASSERT_TRUE(set);
  const Estimate e = moved_truth(set->truth, 0.02, false, 1.0);
  for (std::size_t i = 0; i < set->measured.size(); ++i) {
    Vec6 r, r1;
    Jac6x18 J, J1;
    Mat6 Q;
    sample_linearise(set->measured[i], e, r, J, Q);
    sample_residual_jacobian(set->measured[i], e, r1, J1);
    EXPECT_LT((r - r1).norm(), 1e-12 * (1 + r1.norm())) << i;
    EXPECT_LT((J - J1).norm(), 1e-12 * (1 + J1.norm())) << i;
    const Mat6 Q1 = sample_rotation_covariance(set->measured[i], e);
    EXPECT_LT((Q - Q1).norm(), 1e-12 * (1 + Q1.norm())) << i;
  }
}

// Q_r in closed form against its definition G G^T, with the noise map G
// (residual against right perturbations of the measured rotations of A, B
// and C) taken by central differences, away from the solution.
TEST(CalibResidual, RotationCovarianceIsTheNoiseMapSquared) {
  auto set = test::make_set(13, 12, 0.5, 1.0);
  ASSERT_TRUE(set);
  const Estimate e = moved_truth(set->truth, 0.03, false, 2.0);
  for (std::size_t i = 0; i < set->measured.size(); ++i) {
    const Sample& s = set->measured[i];
    Eigen::Matrix<double, 6, 9> G;
    const double h = 1e-6;
    for (int k = 0; k < 9; ++k) {
      Vec3 w = Vec3::Zero();
      w(k % 3) = h;
      auto moved = [&](double sign) {
        Sample m = s;
        Pose& p = k < 3 ? m.A : (k < 6 ? m.B : m.C);
        p.R = p.R * so3_exp(sign * w);
        return sample_residual(m, e);
      };
      G.col(k) = (moved(1) - moved(-1)) / (2 * h);
    }
    const Mat6 ref = G * G.transpose();
    const Mat6 Q = sample_rotation_covariance(s, e);
    // Block by block: the lever arms (mm) make the translation block 1e5 x
    // the rotation block (rad).
    for (int a = 0; a < 6; a += 3)
      for (int b = 0; b <= a; b += 3) {
        const Mat3 diff = (Q - ref).block<3, 3>(a, b), want = ref.block<3, 3>(a, b);
        EXPECT_LT(diff.norm(), 1e-6 * want.norm()) << "sample " << i << ", block " << a << ", " << b << "\n"
                                                   << Q << "\n\n"
                                                   << ref;
      }
    EXPECT_EQ(Q, Q.transpose()) << "sample " << i;  // exactly symmetric: the Cholesky reads one triangle
  }
}

// The solver hands the linearisation the rotation residual of its last cost
// evaluation: that must be the log it would take itself, to the bit.
TEST(CalibResidual, LinearisationFromAKnownRotationResidualIsTheSame) {
  auto set = test::make_set(14, 12, 0.5, 1.0);
  ASSERT_TRUE(set);
  const Estimate e = moved_truth(set->truth, 0.02, true, 3.0);
  for (std::size_t i = 0; i < set->measured.size(); ++i) {
    const Vec3 theta = sample_residual(set->measured[i], e).head<3>();
    Vec6 r, r1;
    Jac6x18 J, J1;
    Mat6 Q, Q1;
    sample_linearise(set->measured[i], e, r, J, Q);
    sample_linearise(set->measured[i], e, r1, J1, Q1, &theta);
    EXPECT_EQ(r, r1) << i;
    EXPECT_EQ(J, J1) << i;
    EXPECT_EQ(Q, Q1) << i;
  }
}

TEST(CalibResidual, JacobianMatchesFiniteDifferences) {
  auto set = test::make_set(11, 12, 0.5, 1.0);
  ASSERT_TRUE(set);
  const Estimate e = moved_truth(set->truth, 0.02, true, 1.0);
  for (std::size_t i = 0; i < set->measured.size(); ++i) {
    Vec6 r;
    Jac6x18 J;
    sample_residual_jacobian(set->measured[i], e, r, J);
    EXPECT_NEAR((r - sample_residual(set->measured[i], e)).norm(), 0, 1e-12);
    for (int k = 0; k < 18; ++k) {
      const double h = k < 9 ? 1e-6 : 1e-4;
      Vec18 d = Vec18::Zero();
      d(k) = h;
      const Vec6 rp = sample_residual(set->measured[i], apply_step(e, d));
      d(k) = -h;
      const Vec6 rm = sample_residual(set->measured[i], apply_step(e, d));
      const Vec6 fd = (rp - rm) / (2 * h);
      EXPECT_NEAR((fd - J.col(k)).norm(), 0, 1e-6 * std::max(1.0, fd.norm())) << "sample " << i << " param " << k;
    }
  }
}

// The first-order covariance must match the spread of residuals of noisy
// samples at the true X, Y, Z (the lever arms make it far from isotropic).
TEST(CalibResidual, CovarianceMatchesMonteCarlo) {
  auto set = test::make_set(5, 3, 0.0, 0.0);
  ASSERT_TRUE(set);
  NoiseModel nm{deg2rad(0.05), 0.1};
  std::mt19937_64 g(9);
  std::normal_distribution<double> N(0, 1);
  auto noisy = [&](const Pose& p) {
    return Pose{p.R * so3_exp(nm.rot_rad * Vec3(N(g), N(g), N(g))), p.t + nm.trans_mm * Vec3(N(g), N(g), N(g))};
  };
  for (std::size_t i = 0; i < set->exact.size(); ++i) {
    const Mat6 pred = sample_covariance(set->exact[i], set->truth, nm);
    Mat6 emp = Mat6::Zero();
    const int M = 20000;
    for (int k = 0; k < M; ++k) {
      const Sample s{noisy(set->exact[i].A), noisy(set->exact[i].B), noisy(set->exact[i].C)};
      const Vec6 r = sample_residual(s, set->truth);
      emp += r * r.transpose();
    }
    emp /= M;
    // Compare in whitened coordinates: L^-1 emp L^-T should be I (+- 3 % sampling error).
    Eigen::LLT<Mat6> llt(pred);
    Mat6 W = llt.matrixL().solve(emp);
    W = llt.matrixL().solve(W.transpose()).transpose();
    EXPECT_NEAR((W - Mat6::Identity()).cwiseAbs().maxCoeff(), 0, 0.06) << W;
    // and the translation residual is dominated by the lever arm, not by 0.1 mm
    EXPECT_GT(std::sqrt(pred(3, 3) + pred(4, 4) + pred(5, 5)), 0.3);
  }
}

}  // namespace
}  // namespace ovicut::calib
