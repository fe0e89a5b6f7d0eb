#pragma once
// Internal to the kinematics module: the mapping between controller angles q
// and the paper's model angles theta (theta = sign * q - offset), and the
// paper's two rotation blocks. Not part of the public API.
#include <cmath>

#include "algo/base/pose.hpp"
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::kin::detail {

inline Joints to_model(const OpwParameters& p, const Joints& q) {
  Joints th{};
  for (std::size_t i = 0; i < 6; ++i) th[i] = static_cast<double>(p.signs[i]) * q[i] - p.offsets[i];
  return th;
}

// Into (-pi, pi].
inline double wrap_pi(double x) {
  double r = std::remainder(x, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

inline Joints to_controller(const OpwParameters& p, const Joints& th) {
  Joints q{};
  for (std::size_t i = 0; i < 6; ++i) q[i] = wrap_pi(static_cast<double>(p.signs[i]) * (th[i] + p.offsets[i]));
  return q;
}

// Rz(theta1) * Ry(theta23): the orientation of the forearm frame {C}.
inline Mat3 rot_0c(double s1, double c1, double s23, double c23) {
  Mat3 r;
  r << c1 * c23, -s1, c1 * s23,  //
      s1 * c23, c1, s1 * s23,    //
      -s23, 0.0, c23;
  return r;
}

// Rz(theta4) * Ry(theta5) * Rz(theta6): the spherical wrist.
inline Mat3 rot_ce(double t4, double t5, double t6) {
  const double s4 = std::sin(t4), c4 = std::cos(t4), s5 = std::sin(t5), c5 = std::cos(t5);
  const double s6 = std::sin(t6), c6 = std::cos(t6);
  Mat3 r;
  r << c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5,  //
      s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6, s4 * s5,   //
      -s5 * c6, s5 * s6, c5;
  return r;
}

}  // namespace ovicut::kin::detail
