#pragma once
// The ortho-parallel ("OPW") parametrisation of a six-axis arm with a
// spherical wrist (spec robots.md): base height c1, shoulder offset a1, elbow
// offset a2, lateral offset b, upper arm c2, forearm c3, wrist to flange c4.
// Lengths in mm; offsets and limits in radians inside the code.
#include <array>

namespace ovicut {

using Joints = std::array<double, 6>;

struct OpwParameters {
  double a1 = 0, a2 = 0, b = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  Joints offsets{};                     // added to the controller's joint angle, rad
  std::array<int, 6> signs{1, 1, 1, 1, 1, 1};  // sign correction per axis
};

struct JointLimits {
  Joints min{};  // rad
  Joints max{};  // rad
  [[nodiscard]] bool contains(const Joints& q) const {
    for (int i = 0; i < 6; ++i) {
      if (q[static_cast<std::size_t>(i)] < min[static_cast<std::size_t>(i)] ||
          q[static_cast<std::size_t>(i)] > max[static_cast<std::size_t>(i)])
        return false;
    }
    return true;
  }
};

}  // namespace ovicut
