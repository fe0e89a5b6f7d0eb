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
  Mat3 RAX, RYC, RCZ, RQ, E, K, KEt;
  Vec3 uA, uC, tP, tQ, th;
  Vec3 p, q;  // the lever arms R_A u_A and R_Y R_C t_Z (rotation noise of A and of C)
};

// theta: the rotation residual if known (sample_residual at e gives the
// same bits: the same products in the same order), else its log is taken.
Chain chain_of(const Sample& s, const Estimate& e, const Vec3* theta = nullptr) {
  Chain c;
  c.RAX = s.A.R * e.X.R;
  c.RYC = e.Y.R * s.C.R;
  c.RCZ = s.C.R * e.Z.R;
  const Mat3 RP = c.RAX * s.B.R;
  c.RQ = c.RYC * e.Z.R;
  c.uA = e.X.R * s.B.t + e.X.t;
  c.p = s.A.R * c.uA;
  c.tP = c.p + s.A.t;
  c.uC = s.C.R * e.Z.t + s.C.t;
  c.tQ = e.Y.R * c.uC + e.Y.t;
  c.q = c.RYC * e.Z.t;
  c.E = RP.transpose() * c.RQ;
  c.th = theta ? *theta : so3_log(c.E);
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

// Q_r = G G^T for the noise map G restricted to the rotation noise (6 x 9:
// columns w_A, w_B, w_C), in closed form; the rotations in G cancel:
//   G = [ -K E^T R_XB^T   -K E^T   K R_Z^T       ]
//       [ R_A [u_A]x       0       -R_YC [t_Z]x  ]
// top left 3 K K^T; bottom left -[p + q]x R_Q K^T (R_XB E = R_A^T R_Q,
// R [v]x = [R v]x R); bottom right [p]x [p]x^T + [q]x [q]x^T, with
// [v]x [v]x^T = |v|^2 I - v v^T. A third of the products of G G^T.
Mat6 rotation_covariance(const Chain& c) {
  Mat6 Q;
  Q.topLeftCorner<3, 3>().noalias() = 3.0 * c.K.lazyProduct(c.K.transpose());
  Mat3 SR;
  SR.noalias() = skew(c.p + c.q) * c.RQ;
  Q.bottomLeftCorner<3, 3>().noalias() = -SR.lazyProduct(c.K.transpose());
  Mat3 BR = -(c.p * c.p.transpose()) - c.q * c.q.transpose();
  BR.diagonal().array() += c.p.squaredNorm() + c.q.squaredNorm();
  Q.bottomRightCorner<3, 3>() = BR;
  Q.triangularView<Eigen::StrictlyUpper>() = Q.transpose();  // exactly symmetric
  return Q;
}

}  // namespace

void sample_residual_jacobian(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J) {
  residual_and_jacobian(s, e, chain_of(s, e), r, J);
}

void sample_linearise(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J, Mat6& Qr, const Vec3* theta) {
  // One chain for both (the solver's inner loop).
  const Chain c = chain_of(s, e, theta);
  residual_and_jacobian(s, e, c, r, J);
  Qr = rotation_covariance(c);
}

Mat6 sample_rotation_covariance(const Sample& s, const Estimate& e) { return rotation_covariance(chain_of(s, e)); }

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
