#pragma once
// Random viewing geometry of the calibration simulators: directions in a
// cone and frames aimed along a direction. Shared by the sample generator
// (calib_samples.cpp) and the pose designer of config/cell.sim.toml
// (tests/cell_calib/calib_pose_design.cpp), which must draw the same poses.
#include <cmath>
#include <random>

#include "algo/base/pose.hpp"
#include "algo/calib/so3.hpp"

namespace ovicut::sim {

inline Vec3 random_unit(std::mt19937_64& g) {
  std::normal_distribution<double> N(0.0, 1.0);
  Vec3 v(N(g), N(g), N(g));
  return v.normalized();
}

// A unit vector within `cone` rad of axis, uniform in angle.
inline Vec3 in_cone(const Vec3& axis, double cone, std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double a = cone * std::sqrt(U(g));
  Vec3 perp = axis.cross(random_unit(g));
  if (perp.norm() < 1e-9) perp = axis.unitOrthogonal();
  perp.normalize();
  return (std::cos(a) * axis + std::sin(a) * perp).normalized();
}

// A rotation whose z axis is z, rolled by `roll` about it.
inline Mat3 frame_with_z(const Vec3& z, double roll) {
  const Vec3 zz = z.normalized();
  Vec3 x = Vec3::UnitZ().cross(zz);
  if (x.norm() < 1e-6) x = Vec3::UnitX();
  x.normalize();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = zz.cross(x);
  R.col(2) = zz;
  return R * calib::so3_exp(Vec3(0, 0, roll));
}

}  // namespace ovicut::sim
