#pragma once
// Analytic forward and inverse kinematics of an ortho-parallel arm with a
// spherical wrist (Brandstoetter, Angerer, Hofbaur 2014; the formulation of
// ROS-Industrial's opw_kinematics). Pure functions: no allocation, no state,
// no exceptions; safe to call from the control cycle.
//
// Units: mm and rad. Joints are the controller's joint angles q; the model
// angle is theta = sign * q - offset (opw_parameters.hpp). Poses are the
// flange {E} in the robot base {O}: p_O = pose * p_E.
//
// Flange frame at all joints zero (ABB arms, spec robots.md): z_E along +x of
// the base (pointing away from the robot), x_E along -z of the base (down),
// y_E along +y; i.e. R = Ry(+90 deg), ABB tool0's orientation [0.7071, 0,
// 0.7071, 0] at its calibration position.
//
// Branches (index 0..7 of IkSolutions and the argument `branch`):
//   bit0 shoulder: 0 = wrist centre in front of axis 1, 1 = behind it
//                  (axis 1 turned by ~180 deg, the arm reaching over backwards)
//   bit1 elbow:    0 = wrist centre in front of the lower arm (elbow up),
//                  1 = behind it (elbow down)
//   bit2 wrist:    0 = model theta5 >= 0, 1 = flipped (theta5 <= 0, theta4 and
//                  theta6 turned by 180 deg)
// These are exactly the three criteria of ABB's cfx (see robconf()).
#include <array>
#include <optional>

#include "algo/base/pose.hpp"
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::kin {

inline constexpr int kBranchCount = 8;
inline constexpr int kBranchShoulderBack = 1;
inline constexpr int kBranchElbowDown = 2;
inline constexpr int kBranchWristFlip = 4;

// Margin (mm) by which the wrist centre must stay inside the arm's reach
// annulus |c2 - k| < s < c2 + k (k = sqrt(c3^2 + a2^2), s = distance from axis
// 2 to the wrist centre). Poses at the boundary (the arm fully stretched or
// fully folded: an elbow singularity) are refused.
inline constexpr double kReachMarginMm = 1e-6;

// Flange {E} in base {O} for controller joint angles q (rad). Any q is
// accepted (no limit check).
Pose forward(const OpwParameters& p, const Joints& q);

// Wrist centre (intersection of axes 4, 5, 6) in base {O}, mm.
Vec3 wrist_centre(const OpwParameters& p, const Joints& q);

// All eight solutions for a flange pose. valid[i] is false where branch i
// cannot reach the pose (wrist centre outside the reach annulus, or closer to
// axis 1 than the lateral offset b); its q is then all zeros. Valid solutions
// are in (-pi, pi] per axis and are not checked against any limits. Never NaN
// for finite input. At the wrist singularity (theta5 = 0) theta4 is
// atan2 of the residual and theta6 takes up the rest, so forward() of the
// result still reproduces the pose.
struct IkSolutions {
  std::array<Joints, 8> q{};
  std::array<bool, 8> valid{};
};
IkSolutions inverse(const OpwParameters& p, const Pose& flange);

// The solution of one branch (0..7) inside the limits, every axis moved to
// the 360-deg equivalent inside its limits that is nearest to seed (this
// matters for axes 4 and 6, whose ranges exceed one turn, and for the IRB
// 1600's axis 3, -245..+65 deg). nullopt if the branch is unreachable, the
// branch index is out of range, or no equivalent is inside the limits.
std::optional<Joints> inverse_branch(const OpwParameters& p, const JointLimits& lim, const Pose& flange, int branch,
                                     const Joints& seed);

// The in-limit solution (over all branches, as inverse_branch) nearest to
// seed in Euclidean joint-space distance; ties go to the lower branch index.
// nullopt if no branch has one.
struct IkPick {
  Joints q;
  int branch;
};
std::optional<IkPick> inverse_nearest(const OpwParameters& p, const JointLimits& lim, const Pose& flange,
                                      const Joints& seed);

// The wrist centre's largest distance from axis 1 at shoulder height, mm:
// a1 + c2 + sqrt(c3^2 + a2^2) (2605 mm for the IRB 6700-200/2.60).
double reach_mm(const OpwParameters& p);

// ABB robconf [cf1, cf4, cf6, cfx] (RAPID confdata). cf1/cf4/cf6 are the
// quadrants floor(q / 90 deg) of axes 1, 4, 6 (0 for 0..90, -1 for -90..0,
// 2 for 180..270, ...). cfx (0..7) from the branch: 4 * (wrist centre behind
// axis 1) + 2 * (wrist centre behind the lower arm) + (axis 5 negative), i.e.
// 4 * bit0 + 2 * bit1 + bit2 of the branch. For an arm with a sign correction
// of -1 on axis 5 the wrist bit is the model's, not the controller's sign.
std::array<int, 4> robconf(const Joints& q, int branch);

// Time (s) of a synchronised joint move from a to b: max_i |b_i - a_i| /
// speed_i, speeds in rad/s. An axis that moves with speed <= 0 gives
// +infinity; no motion gives 0.
double motion_time_s(const Joints& a, const Joints& b, const Joints& speed);

}  // namespace ovicut::kin
