#pragma once
// Conversions between poses (mm, unit quaternion) and the link's integers
// (micrometres, quaternion * 1e9, w >= 0). Resolution: 1 um, ~2e-9 rad:
// far below what calibration needs (0.1 mm, 0.05 deg noise priors).
#include <optional>

#include "algo/base/pose.hpp"
#include "drivers/robot_link/protocol.hpp"

namespace ovicut::drivers::link {

// nullopt when a coordinate is beyond +-2147 m or q is not finite / zero.
[[nodiscard]] std::optional<WireWaypoint> to_wire(const Vec3& p_mm, const Quat& q);
[[nodiscard]] inline std::optional<WireWaypoint> to_wire(const Pose& pose) { return to_wire(pose.t, Quat(pose.R)); }
// The quaternion is renormalised (rounding); a zero one yields identity.
[[nodiscard]] Pose from_wire(const WireWaypoint& w);

}  // namespace ovicut::drivers::link
