#include "algo/calib/closed_form.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <array>
#include <cmath>

#include "algo/calib/so3.hpp"

namespace ovicut::calib {
namespace {

bool used(std::span<const bool> use, std::size_t i) { return use.empty() || use[i]; }

Mat3 unvec(const Vec9& v) { return Eigen::Map<const Mat3>(v.data()); }  // column-major

// Kronecker product of two 3 x 3 matrices: (a (x) b)(3i+k, 3j+l) = a(i,j) b(k,l).
Mat9 kron(const Mat3& a, const Mat3& b) {
  Mat9 K;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K.block<3, 3>(3 * i, 3 * j) = a(i, j) * b;
  return K;
}

// Pseudo-inverse of a symmetric positive semi-definite 9 x 9 matrix.
// (Products of 9 x 9 and 9 x 3 blocks here are lazy, coefficient-wise: at
// these sizes Eigen's blocked GEMM spends more time packing than multiplying.)
Mat9 pinv_psd(const Mat9& S) {
  Eigen::SelfAdjointEigenSolver<Mat9> es(S);
  const Vec9 ev = es.eigenvalues();
  const double cut = 1e-10 * std::max(ev.maxCoeff(), 1e-300);
  Vec9 inv;
  for (int k = 0; k < 9; ++k) inv(k) = ev(k) > cut ? 1.0 / ev(k) : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

Rotations closed_form_rotations(SampleSpan s, std::span<const bool> use) {
  // Stage 1: R_X from the reduced 9 x 9 problem.
  std::array<Mat9, 9> G;
  for (auto& g : G) g.setZero();
  Mat9 S = Mat9::Zero();
  double n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!used(use, i)) continue;
    const Mat9 P = kron(s[i].B.R.transpose(), s[i].A.R);
    const Eigen::Map<const Vec9> c(s[i].C.R.data());
    S.noalias() += c * c.transpose();
    for (int j = 0; j < 9; ++j) G[static_cast<std::size_t>(j)] += c(j) * P;
    n += 1;
  }
  const Mat9 Sp = pinv_psd(S);
  Mat9 Mx = n * Mat9::Identity();
  for (int k = 0; k < 9; ++k) {
    Mat9 Hk = Mat9::Zero();
    for (int j = 0; j < 9; ++j) Hk += Sp(j, k) * G[static_cast<std::size_t>(j)];
    Mx.noalias() -= Hk.transpose().lazyProduct(G[static_cast<std::size_t>(k)]);
  }
  Eigen::SelfAdjointEigenSolver<Mat9> es(0.5 * (Mx + Mx.transpose()));
  Mat3 MX = unvec(es.eigenvectors().col(0));
  if (MX.determinant() < 0) MX = -MX;
  Rotations out;
  out.RX = nearest_rotation(MX);

  // Stage 2: R_Y and R_Z^T from M_i R_Z^T = R_Y R_C,i.
  Mat9 K = Mat9::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!used(use, i)) continue;
    const Mat3 M = s[i].A.R * out.RX * s[i].B.R;
    K += kron(s[i].C.R.transpose(), M.transpose());
  }
  // u^T K y is maximal for u = vec(R_Z^T), y = vec(R_Y).
  Eigen::JacobiSVD<Mat9> svd(K, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 MY = unvec(svd.matrixV().col(0));
  Mat3 MZt = unvec(svd.matrixU().col(0));
  if (MY.determinant() < 0) {
    MY = -MY;
    MZt = -MZt;
  }
  out.RY = nearest_rotation(MY);
  out.RZ = nearest_rotation(MZt.transpose());
  return out;
}

bool solve_translations(SampleSpan s, std::span<const bool> use, Estimate& e) {
  Mat9 N = Mat9::Zero();
  Vec9 b = Vec9::Zero();
  Eigen::Matrix<double, 3, 9> P;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!used(use, i)) continue;
    const Mat3 RYC = e.Y.R * s[i].C.R;
    P.block<3, 3>(0, 0) = s[i].A.R;
    P.block<3, 3>(0, 3) = -Mat3::Identity();
    P.block<3, 3>(0, 6) = -RYC;
    const Vec3 c = e.Y.R * s[i].C.t - s[i].A.t - s[i].A.R * e.X.R * s[i].B.t;
    N.noalias() += P.transpose().lazyProduct(P);
    b.noalias() += P.transpose() * c;
  }
  Eigen::LDLT<Mat9> ldlt(N);
  if (ldlt.info() != Eigen::Success) return false;
  Vec9 t = ldlt.solve(b);
  // The normal equations square the condition number (the three translations
  // are strongly coupled through the lever arms): refine with the residual
  // of the original equations, two passes.
  for (int pass = 0; pass < 2; ++pass) {
    Vec9 rb = Vec9::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!used(use, i)) continue;
      const Vec3 c = e.Y.R * s[i].C.t - s[i].A.t - s[i].A.R * e.X.R * s[i].B.t;
      const Vec3 res = c - (s[i].A.R * t.segment<3>(0) - t.segment<3>(3) - e.Y.R * s[i].C.R * t.segment<3>(6));
      rb.segment<3>(0) += s[i].A.R.transpose() * res;
      rb.segment<3>(3) -= res;
      rb.segment<3>(6) -= (e.Y.R * s[i].C.R).transpose() * res;
    }
    t += ldlt.solve(rb);
  }
  if (!t.allFinite()) return false;
  e.X.t = t.segment<3>(0);
  e.Y.t = t.segment<3>(3);
  e.Z.t = t.segment<3>(6);
  return true;
}

Expected<Estimate, CalibError> closed_form(SampleSpan s, std::span<const bool> use) {
  const Rotations r = closed_form_rotations(s, use);
  Estimate e;
  e.X.R = r.RX;
  e.Y.R = r.RY;
  e.Z.R = r.RZ;
  if (!e.X.R.allFinite() || !e.Y.R.allFinite() || !e.Z.R.allFinite() || !solve_translations(s, use, e))
    return unexpected(
        make_error(CalibErrorCode::Degenerate, "degenerate sample set: the closed-form solution is undetermined"));
  return e;
}

Identifiability identifiability(SampleSpan s, std::span<const bool> use, const Estimate& e) {
  Mat9 HR = Mat9::Zero();
  Mat9 Ht = Mat9::Zero();
  double n = 0;
  Eigen::Matrix<double, 3, 9> J;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!used(use, i)) continue;
    const Mat3 E = (s[i].A.R * e.X.R * s[i].B.R).transpose() * (e.Y.R * s[i].C.R * e.Z.R);
    J.block<3, 3>(0, 0) = -E.transpose() * s[i].B.R.transpose();
    J.block<3, 3>(0, 3) = (s[i].C.R * e.Z.R).transpose();
    J.block<3, 3>(0, 6) = Mat3::Identity();
    HR.noalias() += J.transpose().lazyProduct(J);
    J.block<3, 3>(0, 0) = s[i].A.R;
    J.block<3, 3>(0, 3) = -Mat3::Identity();
    J.block<3, 3>(0, 6) = -e.Y.R * s[i].C.R;
    Ht.noalias() += J.transpose().lazyProduct(J);
    n += 1;
  }
  Identifiability id;
  if (n <= 0) return id;
  Eigen::SelfAdjointEigenSolver<Mat9> a(HR / n, Eigen::EigenvaluesOnly);
  Eigen::SelfAdjointEigenSolver<Mat9> b(Ht / n, Eigen::EigenvaluesOnly);
  id.rot_min_eig = a.eigenvalues()(0);
  id.trans_min_eig = b.eigenvalues()(0);
  return id;
}

}  // namespace ovicut::calib
