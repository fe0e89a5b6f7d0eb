#include "algo/calib/residual_model.hpp"

#include <Eigen/Cholesky>

#include "algo/calib/so3.hpp"

namespace ovicut::calib {

Vec6 sample_residual(const Sample& s, const Estimate& e) {
  const Pose P = s.A * e.X * s.B;
  const Pose Q = e.Y * s.C * e.Z;
  Vec6 r;
  r.head<3>() = so3_log(P.R.transpose() * Q.R);
  r.tail<3>() = Q.t - P.t;
  return r;
}

void sample_residual_jacobian(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J) {
  const Mat3 RAX = s.A.R * e.X.R;
  const Mat3 RP = RAX * s.B.R;
  const Mat3 RYC = e.Y.R * s.C.R;
  const Mat3 RCZ = s.C.R * e.Z.R;
  const Mat3 RQ = RYC * e.Z.R;
  const Vec3 tP = RAX * s.B.t + s.A.R * e.X.t + s.A.t;
  const Vec3 uC = s.C.R * e.Z.t + s.C.t;
  const Vec3 tQ = e.Y.R * uC + e.Y.t;
  const Mat3 E = RP.transpose() * RQ;
  const Vec3 th = so3_log(E);
  r.head<3>() = th;
  r.tail<3>() = tQ - tP;
  const Mat3 K = jr_inv(th);
  J.setZero();
  J.block<3, 3>(0, 0) = -K * E.transpose() * s.B.R.transpose();
  J.block<3, 3>(0, 3) = K * RCZ.transpose();
  J.block<3, 3>(0, 6) = K;
  J.block<3, 3>(3, 0) = RAX * skew(s.B.t);
  J.block<3, 3>(3, 3) = -e.Y.R * skew(uC);
  J.block<3, 3>(3, 9) = -s.A.R;
  J.block<3, 3>(3, 12) = Mat3::Identity();
  J.block<3, 3>(3, 15) = RYC;
}

void sample_linearise(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J, Mat6& Qr) {
  // sample_residual_jacobian and sample_rotation_covariance in one, sharing
  // the rotations, the log and its Jacobian (the solver's inner loop).
  const Mat3 RAX = s.A.R * e.X.R;
  const Mat3 RXB = e.X.R * s.B.R;
  const Mat3 RP = RAX * s.B.R;
  const Mat3 RYC = e.Y.R * s.C.R;
  const Mat3 RCZ = s.C.R * e.Z.R;
  const Mat3 RQ = RYC * e.Z.R;
  const Vec3 uA = e.X.R * s.B.t + e.X.t;
  const Vec3 tP = s.A.R * uA + s.A.t;
  const Vec3 uC = s.C.R * e.Z.t + s.C.t;
  const Vec3 tQ = e.Y.R * uC + e.Y.t;
  const Mat3 E = RP.transpose() * RQ;
  const Vec3 th = so3_log(E);
  r.head<3>() = th;
  r.tail<3>() = tQ - tP;
  const Mat3 K = jr_inv(th);
  const Mat3 KEt = K * E.transpose();
  J.setZero();
  J.block<3, 3>(0, 0) = -KEt * s.B.R.transpose();
  J.block<3, 3>(0, 3) = K * RCZ.transpose();
  J.block<3, 3>(0, 6) = K;
  J.block<3, 3>(3, 0) = RAX * skew(s.B.t);
  J.block<3, 3>(3, 3) = -e.Y.R * skew(uC);
  J.block<3, 3>(3, 9) = -s.A.R;
  J.block<3, 3>(3, 12) = Mat3::Identity();
  J.block<3, 3>(3, 15) = RYC;
  Eigen::Matrix<double, 6, 9> G = Eigen::Matrix<double, 6, 9>::Zero();
  G.block<3, 3>(0, 0) = -KEt * RXB.transpose();
  G.block<3, 3>(0, 3) = -KEt;
  G.block<3, 3>(0, 6) = K * e.Z.R.transpose();
  G.block<3, 3>(3, 0) = s.A.R * skew(uA);
  G.block<3, 3>(3, 6) = -RYC * skew(e.Z.t);
  Qr.noalias() = G.lazyProduct(G.transpose());
}

Mat6 sample_rotation_covariance(const Sample& s, const Estimate& e) {
  const Mat3 RAX = s.A.R * e.X.R;
  const Mat3 RXB = e.X.R * s.B.R;
  const Mat3 RP = RAX * s.B.R;
  const Mat3 RYC = e.Y.R * s.C.R;
  const Mat3 RQ = RYC * e.Z.R;
  const Mat3 E = RP.transpose() * RQ;
  const Mat3 K = jr_inv(so3_log(E));
  const Vec3 uA = e.X.R * s.B.t + e.X.t;
  // Noise map G restricted to the rotation noise (6 x 9): columns w_A, w_B, w_C.
  Eigen::Matrix<double, 6, 9> G = Eigen::Matrix<double, 6, 9>::Zero();
  const Mat3 KEt = K * E.transpose();
  G.block<3, 3>(0, 0) = -KEt * RXB.transpose();
  G.block<3, 3>(0, 3) = -KEt;
  G.block<3, 3>(0, 6) = K * e.Z.R.transpose();
  G.block<3, 3>(3, 0) = s.A.R * skew(uA);
  G.block<3, 3>(3, 6) = -RYC * skew(e.Z.t);
  return G.lazyProduct(G.transpose());
}

Mat6 sample_covariance(const Sample& s, const Estimate& e, const NoiseModel& n) {
  // The translation noise of A, B and C reaches d through -I, -R_A R_X and
  // R_Y, all orthogonal: 3 s_t^2 I on d, nothing on theta.
  Mat6 cov = sample_rotation_covariance(s, e) * (n.rot_rad * n.rot_rad);
  cov.diagonal().tail<3>().array() += 3.0 * n.trans_mm * n.trans_mm;
  cov.diagonal().head<3>().array() += n.orient_rad * n.orient_rad;
  return cov;
}

Estimate apply_step(const Estimate& e, const Vec18& d) {
  Estimate o;
  o.X.R = e.X.R * so3_exp(d.segment<3>(0));
  o.Y.R = e.Y.R * so3_exp(d.segment<3>(3));
  o.Z.R = e.Z.R * so3_exp(d.segment<3>(6));
  o.X.t = e.X.t + d.segment<3>(9);
  o.Y.t = e.Y.t + d.segment<3>(12);
  o.Z.t = e.Z.t + d.segment<3>(15);
  return o;
}

bool whiten(const Mat6& cov, Vec6& r, Jac6x18* J) {
  Eigen::LLT<Mat6> llt(cov);
  if (llt.info() != Eigen::Success) return false;
  llt.matrixL().solveInPlace(r);
  if (J) llt.matrixL().solveInPlace(*J);
  return true;
}

}  // namespace ovicut::calib
