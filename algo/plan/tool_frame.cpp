#include "algo/plan/tool_frame.hpp"

namespace ovicut::plan {

Mat3 tool_rotation(const Vec3& travel, const Vec3& inward, const Vec3& plane_normal) {
  const Vec3 n = plane_normal.norm() > 0 ? Vec3(plane_normal.normalized()) : Vec3::UnitZ();
  Vec3 x = travel - travel.dot(n) * n;
  if (x.norm() < 1e-9) x = n.unitOrthogonal();
  x.normalize();
  Vec3 z = inward - inward.dot(n) * n;
  z -= z.dot(x) * x;
  if (z.norm() < 1e-9) z = n.cross(x);
  z.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

Quat to_quat(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace ovicut::plan
