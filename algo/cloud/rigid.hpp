#pragma once
// RigidF: a rigid transform in float, for moving millions of scanner points
// (computed in double from Pose, applied in float: 0.1 um at 3 m).
// scan_to_base(Y, A, X) = Y^-1 A X is the merge transform of spec cell.md:
// a scan D_i taken at flange pose A_i lands in {O2} as Q_i = Y^-1 A_i X D_i.
#include <Eigen/Core>

#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

struct RigidF {
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
  [[nodiscard]] Point apply(const Point& p) const { return R * p + t; }
};

inline RigidF to_float(const Pose& T) { return RigidF{T.R.cast<float>(), T.t.cast<float>()}; }

// {S} -> {O2} for one scan: Y^-1 * A * X (all "from {F} to {G}" poses).
inline Pose scan_to_base(const Pose& Y, const Pose& A, const Pose& X) { return Y.inverse() * A * X; }

}  // namespace ovicut::cloud
