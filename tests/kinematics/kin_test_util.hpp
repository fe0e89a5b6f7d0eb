#pragma once
// Shared helpers of the kinematics tests: the arms under test, random joint
// vectors inside the limits, pose distances.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"

namespace ovicut::kin::test {

struct Arm {
  std::string name;
  OpwParameters p;
  JointLimits lim;
};

inline std::vector<Arm> abb_arms() {
  return {{"irb1600", irb1600_10_145_parameters(), irb1600_10_145_limits()},
          {"irb6700", irb6700_200_260_parameters(), irb6700_200_260_limits()}};
}

// An arm that exercises every term: lateral offset b, negative a2, sign
// corrections and offsets on all axes.
inline Arm general_arm() {
  Arm a{"general", {}, {}};
  a.p.a1 = 100;
  a.p.a2 = -50;
  a.p.b = 40;
  a.p.c1 = 500;
  a.p.c2 = 600;
  a.p.c3 = 550;
  a.p.c4 = 100;
  a.p.offsets = {0.1, -0.2, -kPi / 2, 0.3, 0.05, -0.4};
  a.p.signs = {-1, 1, -1, 1, 1, -1};
  a.lim.min.fill(-kPi);
  a.lim.max.fill(kPi);
  return a;
}

inline Joints random_joints(std::mt19937_64& rng, const JointLimits& lim) {
  Joints q{};
  for (std::size_t i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> d(lim.min[i], lim.max[i]);
    q[i] = d(rng);
  }
  return q;
}

inline double pos_err(const Pose& a, const Pose& b) { return (a.t - b.t).norm(); }
inline double rot_err(const Pose& a, const Pose& b) { return (a.R - b.R).cwiseAbs().maxCoeff(); }

inline double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); }

inline double joints_diff_mod_2pi(const Joints& a, const Joints& b) {
  double m = 0;
  for (std::size_t i = 0; i < 6; ++i) m = std::max(m, angle_diff(a[i], b[i]));
  return m;
}

inline bool all_finite(const Joints& q) {
  return std::all_of(q.begin(), q.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace ovicut::kin::test
