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

namespace {

// The rotations, lever arms and rotation residual of one sample at an
// estimate, shared by the residual's Jacobian and its rotation covariance.
struct Chain {
  Mat3 RAX, RXB, RYC, RCZ, E, K, KEt;
  Vec3 uA, uC, tP, tQ, th;
};

Chain chain_of(const Sample& s, const Estimate& e) {
  Chain c;
  c.RAX = s.A.R * e.X.R;
  c.RXB = e.X.R * s.B.R;
  c.RYC = e.Y.R * s.C.R;
  c.RCZ = s.C.R * e.Z.R;
  const Mat3 RP = c.RAX * s.B.R;
  const Mat3 RQ = c.RYC * e.Z.R;
  c.uA = e.X.R * s.B.t + e.X.t;
  c.tP = s.A.R * c.uA + s.A.t;
  c.uC = s.C.R * e.Z.t + s.C.t;
  c.tQ = e.Y.R * c.uC + e.Y.t;
  c.E = RP.transpose() * RQ;
  c.th = so3_log(c.E);
  c.K = jr_inv(c.th);
  c.KEt = c.K * c.E.transpose();
  return c;
}

void residual_and_jacobian(const Sample& s, const Estimate& e, const Chain& c, Vec6& r, Jac6x18& J) {
  r.head<3>() = c.th;
  r.tail<3>() = c.tQ - c.tP;
  J.setZero();
  J.block<3, 3>(0, 0) = -c.KEt * s.B.R.transpose();
  J.block<3, 3>(0, 3) = c.K * c.RCZ.transpose();
  J.block<3, 3>(0, 6) = c.K;
  J.block<3, 3>(3, 0) = c.RAX * skew(s.B.t);
  J.block<3, 3>(3, 3) = -e.Y.R * skew(c.uC);
  J.block<3, 3>(3, 9) = -s.A.R;
  J.block<3, 3>(3, 12) = Mat3::Identity();
  J.block<3, 3>(3, 15) = c.RYC;
}

// Noise map G restricted to the rotation noise (6 x 9: columns w_A, w_B,
// w_C), and Q_r = G G^T.
Mat6 rotation_covariance(const Sample& s, const Estimate& e, const Chain& c) {
  Eigen::Matrix<double, 6, 9> G = Eigen::Matrix<double, 6, 9>::Zero();
  G.block<3, 3>(0, 0) = -c.KEt * c.RXB.transpose();
  G.block<3, 3>(0, 3) = -c.KEt;
  G.block<3, 3>(0, 6) = c.K * e.Z.R.transpose();
  G.block<3, 3>(3, 0) = s.A.R * skew(c.uA);
  G.block<3, 3>(3, 6) = -c.RYC * skew(e.Z.t);
  return G.lazyProduct(G.transpose());
}

}  // namespace

void sample_residual_jacobian(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J) {
  residual_and_jacobian(s, e, chain_of(s, e), r, J);
}

void sample_linearise(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J, Mat6& Qr) {
  // One chain for both (the solver's inner loop).
  const Chain c = chain_of(s, e);
  residual_and_jacobian(s, e, c, r, J);
  Qr = rotation_covariance(s, e, c);
}

Mat6 sample_rotation_covariance(const Sample& s, const Estimate& e) {
  return rotation_covariance(s, e, chain_of(s, e));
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
