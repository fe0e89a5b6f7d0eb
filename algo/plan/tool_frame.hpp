#pragma once
// The cutter's tool frame {U} on a path (docs/tool-frame.md):
//   x_U = direction of travel (the path tangent, in the cut plane);
//   z_U = into the carcass: the inward surface normal projected into the cut
//         plane and made orthogonal to x_U;
//   y_U = z_U x x_U, the normal of the cut plane (for the horizontal cuts it
//         points down, -z of {O2}).
// The blade (the x_U-z_U plane) thus lies in the cut plane. The flange target
// of a tool pose W is W * U^-1 (U = the cutter's tool frame in {E2}).
#include "algo/base/pose.hpp"

namespace ovicut::plan {

// Rotation [x_U y_U z_U] from the travel direction, the inward normal and the
// cut plane's normal (none needs to be unit). Falls back to a frame built
// from the plane normal alone if travel or inward is degenerate.
Mat3 tool_rotation(const Vec3& travel, const Vec3& inward, const Vec3& plane_normal);

// Unit quaternion of R with w >= 0 (scalar first in files, the ABB order).
Quat to_quat(const Mat3& R);

// Flange pose for a tool pose W = (R, tcp).
inline Pose flange_target(const Pose& W, const Pose& tool) { return W * tool.inverse(); }

}  // namespace ovicut::plan
