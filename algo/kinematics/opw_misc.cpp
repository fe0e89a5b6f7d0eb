#include <algorithm>
#include <cmath>
#include <limits>

#include "algo/kinematics/opw.hpp"

namespace ovicut::kin {

double reach_mm(const OpwParameters& p) { return p.a1 + p.c2 + std::hypot(p.c3, p.a2); }

std::array<int, 4> robconf(const Joints& q, int branch) {
  const auto quadrant = [](double a) { return static_cast<int>(std::floor(a / (kPi / 2.0))); };
  const int cfx =
      4 * (branch & kBranchShoulderBack) + (branch & kBranchElbowDown) + ((branch & kBranchWristFlip) != 0 ? 1 : 0);
  return {quadrant(q[0]), quadrant(q[3]), quadrant(q[5]), cfx};
}

double motion_time_s(const Joints& a, const Joints& b, const Joints& speed) {
  double t = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double d = std::abs(b[i] - a[i]);
    if (d == 0.0) continue;
    if (!(speed[i] > 0.0)) return std::numeric_limits<double>::infinity();
    t = std::max(t, d / speed[i]);
  }
  return t;
}

}  // namespace ovicut::kin
