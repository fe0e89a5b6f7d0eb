#pragma once
// The ortho-parallel ("OPW") parametrisation of a six-axis arm with a
// spherical wrist (spec robots.md): base height c1, shoulder offset a1, elbow
// offset a2, lateral offset b, upper arm c2, forearm c3, wrist to flange c4.
// Lengths in mm; offsets and limits in radians inside the code.
//
// Joint convention (the opw_kinematics one, docs/kinematics.md): the model
// angle of the paper is theta_i = signs_i * q_i - offsets_i, where q_i is the
// controller's joint angle. With offsets (0, 0, -90, 0, 0, 0) deg this puts the
// paper's zero (arm straight up) at ABB's q3 = -90 deg, and ABB's zero (upper
// arm up, forearm horizontal, flange on +x) at theta3 = +90 deg, reproducing
// the zero-pose table of spec robots.md.
#include <array>
#include <cstddef>

namespace ovicut {

using Joints = std::array<double, 6>;

struct OpwParameters {
  double a1 = 0, a2 = 0, b = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  Joints offsets{};                            // rad: theta = sign * q - offset (see above)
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

// The kinematics module's own spellings of the same types.
namespace kin {
using ovicut::JointLimits;
using ovicut::Joints;
using ovicut::OpwParameters;
}  // namespace kin

}  // namespace ovicut
