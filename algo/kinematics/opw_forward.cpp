#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/opw_model.hpp"

namespace ovicut::kin {
namespace {

// Wrist centre and forearm orientation from the model angles.
Vec3 centre_from_model(const OpwParameters& p, const Joints& th) {
  const double psi3 = std::atan2(p.a2, p.c3);
  const double k = std::hypot(p.a2, p.c3);
  const double x1 = p.c2 * std::sin(th[1]) + k * std::sin(th[1] + th[2] + psi3) + p.a1;
  const double z1 = p.c2 * std::cos(th[1]) + k * std::cos(th[1] + th[2] + psi3);
  const double s1 = std::sin(th[0]), c1 = std::cos(th[0]);
  return {x1 * c1 - p.b * s1, x1 * s1 + p.b * c1, z1 + p.c1};
}

}  // namespace

Vec3 wrist_centre(const OpwParameters& p, const Joints& q) { return centre_from_model(p, detail::to_model(p, q)); }

Pose forward(const OpwParameters& p, const Joints& q) {
  const Joints th = detail::to_model(p, q);
  const double t23 = th[1] + th[2];
  const Mat3 r0c = detail::rot_0c(std::sin(th[0]), std::cos(th[0]), std::sin(t23), std::cos(t23));
  Pose e;
  e.R = r0c * detail::rot_ce(th[3], th[4], th[5]);
  e.t = centre_from_model(p, th) + p.c4 * e.R.col(2);
  return e;
}

}  // namespace ovicut::kin
