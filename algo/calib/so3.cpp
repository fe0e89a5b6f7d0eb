#include "algo/calib/so3.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "algo/calib/types.hpp"

namespace ovicut::calib {

CalibError make_error(CalibErrorCode code, const char* fmt, ...) {
  CalibError e;
  e.code = code;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(e.text.data(), e.text.size(), fmt, ap);
  va_end(ap);
  return e;
}

Mat3 skew(const Vec3& w) {
  Mat3 S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

Mat3 so3_exp(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const Mat3 W = skew(w);
  if (th2 < 1e-16) return Mat3::Identity() + W + 0.5 * W * W;
  const double th = std::sqrt(th2);
  return Mat3::Identity() + (std::sin(th) / th) * W + ((1.0 - std::cos(th)) / th2) * W * W;
}

Vec3 so3_log(const Mat3& R) {
  Quat q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / q.w();
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

Mat3 jr_inv(const Vec3& t) {
  // I + T / 2 + c T^2 with T = [t]x, T^2 = t t^T - |t|^2 I (no matrix product).
  const double th2 = t.squaredNorm();
  double c = 1.0 / 12.0;
  if (th2 >= 1e-10) {
    const double th = std::sqrt(th2);
    c = 1.0 / th2 - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th));
  }
  Mat3 K = c * (t * t.transpose()) + 0.5 * skew(t);
  K.diagonal().array() += 1.0 - c * th2;
  return K;
}

Mat3 nearest_orthogonal(const Mat3& M) {
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Mat3 nearest_rotation(const Mat3& M) {
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3 V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

double rotation_angle_between(const Mat3& R1, const Mat3& R2) { return so3_log(R1.transpose() * R2).norm(); }

}  // namespace ovicut::calib
