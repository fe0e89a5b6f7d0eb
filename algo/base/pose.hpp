#pragma once
// Rigid transforms. A pose "from {F} to {G}" is the pose of {G} expressed in
// {F}: p_F = T * p_G (spec cell.md). Millimetres; radians inside the code,
// degrees only in files and on the command line.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ovicut {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;

// A rigid transform stored as rotation + translation (no scale, no shear).
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();

  static Pose identity() { return {}; }
  static Pose from_matrix(const Mat4& m) { return Pose{m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()}; }
  [[nodiscard]] Mat4 matrix() const {
    Mat4 m = Mat4::Identity();
    m.topLeftCorner<3, 3>() = R;
    m.topRightCorner<3, 1>() = t;
    return m;
  }
  [[nodiscard]] Pose inverse() const { return Pose{R.transpose(), -(R.transpose() * t)}; }
  [[nodiscard]] Vec3 apply(const Vec3& p) const { return R * p + t; }
  Pose operator*(const Pose& o) const { return Pose{R * o.R, R * o.t + t}; }
};

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double d) { return d * kPi / 180.0; }
constexpr double rad2deg(double r) { return r * 180.0 / kPi; }

}  // namespace ovicut
