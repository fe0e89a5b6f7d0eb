#include <algorithm>
#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/opw_model.hpp"

namespace ovicut::kin {
namespace {

// Wrist angles (theta4, theta5 >= 0, theta6) for forearm orientation r0c.
// theta4/theta5 come from the flange z axis seen in {C}; theta6 is solved
// given theta4, which stays exact at the singularity theta5 = 0 (there only
// theta4 + theta6 is defined and theta4 is whatever the residual says).
void wrist(const Mat3& r0c, const Mat3& r, double& t4, double& t5, double& t6) {
  const Mat3 rce = r0c.transpose() * r;
  const double vx = rce(0, 2), vy = rce(1, 2), vz = rce(2, 2);
  t4 = std::atan2(vy, vx);
  t5 = std::atan2(std::hypot(vx, vy), vz);
  const double s4 = std::sin(t4), c4 = std::cos(t4);
  t6 = std::atan2(-s4 * rce(0, 0) + c4 * rce(1, 0), -s4 * rce(0, 1) + c4 * rce(1, 1));
}

}  // namespace

IkSolutions inverse(const OpwParameters& p, const Pose& flange) {
  IkSolutions out;  // q all zeros, valid all false
  const Vec3 c = flange.t - p.c4 * flange.R.col(2);
  const double r2 = c.x() * c.x() + c.y() * c.y();
  const double b2 = p.b * p.b;
  if (!(r2 >= b2)) return out;  // also refuses NaN

  const double nx1 = std::sqrt(r2 - b2) - p.a1;
  const double phi = std::atan2(c.y(), c.x());
  const double lat = std::atan2(p.b, nx1 + p.a1);
  const double dz = c.z() - p.c1;
  const double k2 = p.a2 * p.a2 + p.c3 * p.c3;
  const double k = std::sqrt(k2);
  const double psi3 = std::atan2(p.a2, p.c3);
  const double lo = std::abs(p.c2 - k) + kReachMarginMm;
  const double hi = p.c2 + k - kReachMarginMm;

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    // Wrist centre in the arm plane relative to axis 2; the back shoulder has
    // axis 1 turned by 180 deg and axis 2 on the far side from the wrist centre.
    const double nx = shoulder == 0 ? nx1 : -(nx1 + 2.0 * p.a1);
    const double s2 = nx * nx + dz * dz;
    const double s = std::sqrt(s2);
    if (!(s > lo && s < hi)) continue;
    const double t1 = shoulder == 0 ? phi - lat : phi + lat - kPi;
    const double along = std::atan2(nx, dz);
    // Elbow angle beta = theta3 + psi3 from the triangle (c2, k, s).
    const double cb = std::clamp((s2 - p.c2 * p.c2 - k2) / (2.0 * p.c2 * k), -1.0, 1.0);
    const double sb_abs = std::sqrt((1.0 - cb) * (1.0 + cb));
    for (int elbow = 0; elbow < 2; ++elbow) {
      const double sb = elbow == 0 ? sb_abs : -sb_abs;
      const double t3 = std::atan2(sb, cb) - psi3;
      // theta2 from theta3 (not from a second acos) so that the two agree and
      // the wrist centre is met to rounding even near the stretched arm.
      const double t2 = along - std::atan2(k * sb, p.c2 + k * cb);
      const Mat3 r0c = detail::rot_0c(std::sin(t1), std::cos(t1), std::sin(t2 + t3), std::cos(t2 + t3));
      double t4 = 0, t5 = 0, t6 = 0;
      wrist(r0c, flange.R, t4, t5, t6);
      const int b = shoulder + 2 * elbow;
      out.q[static_cast<std::size_t>(b)] = detail::to_controller(p, {t1, t2, t3, t4, t5, t6});
      out.q[static_cast<std::size_t>(b + kBranchWristFlip)] =
          detail::to_controller(p, {t1, t2, t3, t4 + kPi, -t5, t6 + kPi});
      out.valid[static_cast<std::size_t>(b)] = true;
      out.valid[static_cast<std::size_t>(b + kBranchWristFlip)] = true;
    }
  }
  return out;
}

}  // namespace ovicut::kin
