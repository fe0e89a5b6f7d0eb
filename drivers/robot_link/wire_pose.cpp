#include "drivers/robot_link/wire_pose.hpp"

#include <cmath>

namespace ovicut::drivers::link {

std::optional<WireWaypoint> to_wire(const Vec3& p, const Quat& q_in) {
  const double n = q_in.norm();
  if (!std::isfinite(n) || n < 1e-9) return std::nullopt;
  Quat q = q_in;
  q.coeffs() /= n;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  WireWaypoint w{};
  for (int i = 0; i < 3; ++i) {
    const double um = std::round(p[i] * 1000.0);
    if (!std::isfinite(um) || std::abs(um) > 2147483000.0) return std::nullopt;
    w[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(um);
  }
  w[3] = static_cast<std::int32_t>(std::lround(q.w() * kQuatScale));
  w[4] = static_cast<std::int32_t>(std::lround(q.x() * kQuatScale));
  w[5] = static_cast<std::int32_t>(std::lround(q.y() * kQuatScale));
  w[6] = static_cast<std::int32_t>(std::lround(q.z() * kQuatScale));
  return w;
}

Pose from_wire(const WireWaypoint& w) {
  Pose p;
  p.t = Vec3(w[0] * 1e-3, w[1] * 1e-3, w[2] * 1e-3);
  Quat q(w[3] / kQuatScale, w[4] / kQuatScale, w[5] / kQuatScale, w[6] / kQuatScale);
  if (q.norm() < 1e-9) q = Quat::Identity();
  p.R = q.normalized().toRotationMatrix();
  return p;
}

}  // namespace ovicut::drivers::link
