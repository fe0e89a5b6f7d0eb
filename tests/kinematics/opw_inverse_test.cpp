// inverse(): every valid branch maps back to the pose; the branch that
// generated a pose is among the solutions and carries the right bits; reach
// boundaries; the wrist singularity.
#include <gtest/gtest.h>

#include "kin_test_util.hpp"

namespace ovicut::kin {
namespace {

constexpr double kTol = 1e-9;

// The branch bits of q read from the geometry, independently of the solver's
// formulas: wrist centre relative to axis 1 and to the lower arm (line from
// axis 2 to axis 3), and the sign of the model's theta5.
int geometric_branch(const OpwParameters& p, const Joints& q) {
  const double t1 = static_cast<double>(p.signs[0]) * q[0] - p.offsets[0];
  const double t2 = static_cast<double>(p.signs[1]) * q[1] - p.offsets[1];
  const double t5 = static_cast<double>(p.signs[4]) * q[4] - p.offsets[4];
  const Mat3 rz = Eigen::AngleAxisd(t1, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 j2 = rz * Vec3(p.a1, p.b, 0) + Vec3(0, 0, p.c1);
  const Vec3 j3 = j2 + rz * Vec3(p.c2 * std::sin(t2), 0, p.c2 * std::cos(t2));
  const Vec3 c = wrist_centre(p, q);
  const Vec3 x_arm = rz * Vec3::UnitX(), y_arm = rz * Vec3::UnitY();
  const bool behind_axis1 = (c - Vec3(0, 0, c.z())).dot(x_arm) < 0;
  const bool behind_lower_arm = (j3 - j2).cross(c - j2).dot(y_arm) < 0;
  const bool flipped = std::remainder(t5, 2 * kPi) < 0;
  return (behind_axis1 ? 1 : 0) + (behind_lower_arm ? 2 : 0) + (flipped ? 4 : 0);
}

// Random joints -> forward -> inverse -> forward, over the limits of each arm.
void round_trip(const test::Arm& arm, std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  double worst_pos = 0, worst_rot = 0;
  int solutions = 0, skipped_bits = 0;
  for (int i = 0; i < n; ++i) {
    const Joints q = test::random_joints(rng, arm.lim);
    const Pose target = forward(arm.p, q);
    const IkSolutions s = inverse(arm.p, target);
    bool found = false;
    for (int b = 0; b < kBranchCount; ++b) {
      const auto bi = static_cast<std::size_t>(b);
      ASSERT_TRUE(test::all_finite(s.q[bi])) << arm.name << " branch " << b;
      if (!s.valid[bi]) continue;
      ++solutions;
      const Pose back = forward(arm.p, s.q[bi]);
      worst_pos = std::max(worst_pos, test::pos_err(back, target));
      worst_rot = std::max(worst_rot, test::rot_err(back, target));
      ASSERT_LT(test::pos_err(back, target), kTol) << arm.name << " sample " << i << " branch " << b;
      ASSERT_LT(test::rot_err(back, target), kTol) << arm.name << " sample " << i << " branch " << b;
      if (test::joints_diff_mod_2pi(s.q[bi], q) < 1e-7) {
        found = true;
        // Near a singularity two branches coincide and the bits are moot.
        const double t3 = static_cast<double>(arm.p.signs[2]) * q[2] - arm.p.offsets[2];
        const double t5 = static_cast<double>(arm.p.signs[4]) * q[4] - arm.p.offsets[4];
        const double elbow = std::sin(t3 + std::atan2(arm.p.a2, arm.p.c3));
        if (std::abs(std::sin(t5)) < 1e-6 || std::abs(elbow) < 1e-6) {
          ++skipped_bits;
        } else {
          EXPECT_EQ(b, geometric_branch(arm.p, q)) << arm.name << " sample " << i;
        }
      }
    }
    // Samples whose wrist centre sits on the reach boundary are refused; in
    // practice the chance of drawing one is nil, so demand the original back.
    EXPECT_TRUE(found) << arm.name << " sample " << i << ": generating joints not among the solutions";
  }
  EXPECT_GT(solutions, 4 * n);  // most poses have 8 (at least 4) solutions
  EXPECT_LT(skipped_bits, n / 100 + 1);
  std::printf("%s: %d samples, %d solutions, worst |dt| %.3g mm, worst |dR| %.3g\n", arm.name.c_str(), n, solutions,
              worst_pos, worst_rot);
}

TEST(KinInverse, RoundTripIrb1600) { round_trip(test::abb_arms()[0], 11, 5000); }
TEST(KinInverse, RoundTripIrb6700) { round_trip(test::abb_arms()[1], 12, 5000); }
// Lateral offset b, sign corrections and offsets on every axis.
TEST(KinInverse, RoundTripGeneralArm) { round_trip(test::general_arm(), 13, 3000); }

TEST(KinInverse, ZeroPoseHasEightDistinctSolutionsWithBranchZeroAtZero) {
  for (const auto& arm : test::abb_arms()) {
    const IkSolutions s = inverse(arm.p, forward(arm.p, Joints{}));
    for (int b = 0; b < kBranchCount; ++b) EXPECT_TRUE(s.valid[static_cast<std::size_t>(b)]) << b;
    EXPECT_LT(test::joints_diff_mod_2pi(s.q[0], Joints{}), 1e-12) << arm.name;
    for (int a = 0; a < kBranchCount; ++a)
      for (int b = a + 1; b < kBranchCount; ++b)
        EXPECT_GT(test::joints_diff_mod_2pi(s.q[static_cast<std::size_t>(a)], s.q[static_cast<std::size_t>(b)]), 1e-3)
            << arm.name << " " << a << " " << b;
  }
}

TEST(KinInverse, SolutionsAreWrappedToPlusMinusPi) {
  std::mt19937_64 rng(15);
  const test::Arm arm = test::abb_arms()[0];
  for (int i = 0; i < 200; ++i) {
    const IkSolutions s = inverse(arm.p, forward(arm.p, test::random_joints(rng, arm.lim)));
    for (std::size_t b = 0; b < 8; ++b)
      for (double v : s.q[b]) {
        EXPECT_GT(v, -kPi);
        EXPECT_LE(v, kPi);
      }
  }
}

// A flange pose whose wrist centre lies at distance `dist` from axis 2 in
// direction `elev` (0 = horizontal forward, pi/2 = straight up) of the arm
// plane turned by `azim`, with the flange z axis along that direction.
Pose pose_at_distance(const OpwParameters& p, double azim, double elev, double dist) {
  const Mat3 rz = Eigen::AngleAxisd(azim, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 dir = rz * Vec3(std::cos(elev), 0, std::sin(elev));
  const Vec3 c = rz * Vec3(p.a1, p.b, 0) + Vec3(0, 0, p.c1) + dist * dir;
  Pose e;
  e.R = rz * Eigen::AngleAxisd(kPi / 2 - elev, Vec3::UnitY()).toRotationMatrix();
  e.t = c + p.c4 * e.R.col(2);
  return e;
}

TEST(KinInverse, ReachBoundary) {
  for (const auto& arm : test::abb_arms()) {
    const double k = std::hypot(arm.p.c3, arm.p.a2);
    const double outer = arm.p.c2 + k;
    for (double azim : {0.0, 0.7, -2.0, 3.0}) {
      for (double elev : {0.0, 0.5, kPi / 2, -0.4}) {
        for (double beyond : {0.0, 1e-7, 1.0, 100.0}) {
          const IkSolutions s = inverse(arm.p, pose_at_distance(arm.p, azim, elev, outer + beyond));
          for (std::size_t b = 0; b < 8; ++b) {
            EXPECT_FALSE(s.valid[b]) << arm.name << " beyond " << beyond << " branch " << b;
            EXPECT_TRUE(test::all_finite(s.q[b]));
          }
        }
        for (double inside : {1e-4, 1e-2, 1.0}) {
          const Pose target = pose_at_distance(arm.p, azim, elev, outer - inside);
          const IkSolutions s = inverse(arm.p, target);
          // The front shoulder reaches; the back one (axis 2 on the far side)
          // does not, as the wrist centre is 2 * a1 further from it.
          for (std::size_t b : {0U, 2U, 4U, 6U}) {
            ASSERT_TRUE(s.valid[b]) << arm.name << " inside " << inside << " branch " << b;
            EXPECT_LT(test::pos_err(forward(arm.p, s.q[b]), target), kTol);
            EXPECT_LT(test::rot_err(forward(arm.p, s.q[b]), target), kTol);
          }
          for (std::size_t b : {1U, 3U, 5U, 7U}) EXPECT_FALSE(s.valid[b]);
        }
      }
    }
  }
}

TEST(KinInverse, ReachMmIsTheHorizontalBoundary) {
  // Wrist centre at reach_mm() from axis 1, at shoulder height: refused; 1 mm
  // inside: accepted.
  for (const auto& arm : test::abb_arms()) {
    Pose e;
    e.R = Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();
    e.t = Vec3(reach_mm(arm.p) + arm.p.c4, 0, arm.p.c1);
    const IkSolutions at = inverse(arm.p, e);
    for (bool v : at.valid) EXPECT_FALSE(v) << arm.name;
    e.t.x() -= 1.0;
    EXPECT_TRUE(inverse(arm.p, e).valid[0]) << arm.name;
  }
}

TEST(KinInverse, FoldedInnerBoundaryRefused) {
  // The IRB 1600 cannot bring its wrist centre closer than |c2 - c3| = 100 mm
  // to axis 2.
  const OpwParameters p = irb1600_10_145_parameters();
  for (double d : {0.0, 50.0, 100.0}) {
    const IkSolutions s = inverse(p, pose_at_distance(p, 0.3, 0.8, d));
    for (std::size_t b : {0U, 2U, 4U, 6U}) EXPECT_FALSE(s.valid[b]) << d;
  }
  EXPECT_TRUE(inverse(p, pose_at_distance(p, 0.3, 0.8, 100.01)).valid[0]);
}

TEST(KinInverse, WristSingularityIsFiniteAndExact) {
  std::mt19937_64 rng(16);
  for (const auto& arm : test::abb_arms()) {
    for (int i = 0; i < 500; ++i) {
      Joints q = test::random_joints(rng, arm.lim);
      q[4] = 0.0;
      const Pose target = forward(arm.p, q);
      const IkSolutions s = inverse(arm.p, target);
      bool found = false;
      for (std::size_t b = 0; b < 8; ++b) {
        ASSERT_TRUE(test::all_finite(s.q[b]));
        if (!s.valid[b]) continue;
        EXPECT_LT(test::pos_err(forward(arm.p, s.q[b]), target), kTol) << arm.name << " " << b;
        EXPECT_LT(test::rot_err(forward(arm.p, s.q[b]), target), kTol) << arm.name << " " << b;
        // Same arm configuration: only q4 + q6 is defined.
        Joints a = s.q[b], g = q;
        a[3] = a[5] = g[3] = g[5] = 0;
        if (test::joints_diff_mod_2pi(a, g) < 1e-7 && std::abs(s.q[b][4]) < 1e-7) {
          EXPECT_LT(test::angle_diff(s.q[b][3] + s.q[b][5], q[3] + q[5]), 1e-9);
          found = true;
        }
      }
      EXPECT_TRUE(found) << arm.name << " sample " << i;
    }
  }
}

TEST(KinInverse, NonFiniteInputIsRefused) {
  const OpwParameters p = irb6700_200_260_parameters();
  Pose e = forward(p, Joints{});
  e.t.x() = std::nan("");
  const IkSolutions s = inverse(p, e);
  for (std::size_t b = 0; b < 8; ++b) {
    EXPECT_FALSE(s.valid[b]);
    EXPECT_TRUE(test::all_finite(s.q[b]));
  }
}

TEST(KinInverse, WristCentreOnAxis1IsFinite) {
  // Shoulder singularity: the wrist centre on axis 1 (b = 0); every q1 works.
  const OpwParameters p = irb6700_200_260_parameters();
  Pose e;
  e.R = Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();  // flange down
  e.t = Vec3(0, 0, 1800 - p.c4);
  const IkSolutions s = inverse(p, e);
  int valid = 0;
  for (std::size_t b = 0; b < 8; ++b) {
    ASSERT_TRUE(test::all_finite(s.q[b]));
    if (!s.valid[b]) continue;
    ++valid;
    EXPECT_LT(test::pos_err(forward(p, s.q[b]), e), kTol) << b;
    EXPECT_LT(test::rot_err(forward(p, s.q[b]), e), kTol) << b;
  }
  EXPECT_EQ(valid, 8);
}

}  // namespace
}  // namespace ovicut::kin
