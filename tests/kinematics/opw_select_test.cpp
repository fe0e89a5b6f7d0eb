// inverse_branch / inverse_nearest: limits, the 360-deg equivalents of the
// wrist axes, the nearest pick.
#include <gtest/gtest.h>

#include "kin_test_util.hpp"

namespace ovicut::kin {
namespace {

double dist(const Joints& a, const Joints& b) {
  double d = 0;
  for (std::size_t i = 0; i < 6; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(d);
}

TEST(KinSelect, NearestToItselfReturnsTheGeneratingJoints) {
  std::mt19937_64 rng(21);
  for (const auto& arm : test::abb_arms()) {
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
      const Joints q = test::random_joints(rng, arm.lim);
      if (std::abs(std::sin(q[4])) < 1e-6) continue;  // wrist singular: q4, q6 not unique
      const auto pick = inverse_nearest(arm.p, arm.lim, forward(arm.p, q), q);
      ASSERT_TRUE(pick.has_value()) << arm.name << " sample " << i;
      EXPECT_LT(dist(pick->q, q), 1e-7) << arm.name << " sample " << i;
      ++checked;
    }
    EXPECT_GT(checked, 1990);
  }
}

TEST(KinSelect, ResultsInsideLimitsAndOnTarget) {
  std::mt19937_64 rng(22);
  for (const auto& arm : test::abb_arms()) {
    for (int i = 0; i < 1000; ++i) {
      const Pose target = forward(arm.p, test::random_joints(rng, arm.lim));
      const Joints seed = test::random_joints(rng, arm.lim);
      for (int b = 0; b < kBranchCount; ++b) {
        const auto q = inverse_branch(arm.p, arm.lim, target, b, seed);
        if (!q) continue;
        EXPECT_TRUE(arm.lim.contains(*q)) << arm.name;
        EXPECT_LT(test::pos_err(forward(arm.p, *q), target), 1e-9);
        EXPECT_LT(test::rot_err(forward(arm.p, *q), target), 1e-9);
      }
      const auto pick = inverse_nearest(arm.p, arm.lim, target, seed);
      ASSERT_TRUE(pick.has_value());
      EXPECT_TRUE(arm.lim.contains(pick->q));
      // No branch offers an in-limit solution nearer to the seed.
      for (int b = 0; b < kBranchCount; ++b) {
        const auto q = inverse_branch(arm.p, arm.lim, target, b, seed);
        if (q) {
          EXPECT_GE(dist(*q, seed), dist(pick->q, seed) - 1e-12) << b;
        }
      }
      EXPECT_EQ(inverse_branch(arm.p, arm.lim, target, pick->branch, seed)->at(0), pick->q[0]);
    }
  }
}

TEST(KinSelect, WristAxesTakeTheEquivalentNearestToSeed) {
  const test::Arm arm = test::abb_arms()[1];  // IRB 6700: axis 6 +-360, axis 4 +-300
  const Joints q{0.1, 0.2, -0.3, deg2rad(250), 0.7, deg2rad(350)};
  const Pose target = forward(arm.p, q);
  auto near_seed = inverse_nearest(arm.p, arm.lim, target, q);
  ASSERT_TRUE(near_seed);
  EXPECT_NEAR(near_seed->q[3], deg2rad(250), 1e-9);
  EXPECT_NEAR(near_seed->q[5], deg2rad(350), 1e-9);
  Joints seed0 = q;
  seed0[3] = 0;
  seed0[5] = 0;
  const auto b = inverse_branch(arm.p, arm.lim, target, near_seed->branch, seed0);
  ASSERT_TRUE(b);
  EXPECT_NEAR((*b)[3], deg2rad(-110), 1e-9);
  EXPECT_NEAR((*b)[5], deg2rad(-10), 1e-9);
}

TEST(KinSelect, Irb1600Axis3BelowMinus180IsFound) {
  // Axis 3 of the IRB 1600 runs -245..+65 deg; inverse() wraps -200 to +160.
  const test::Arm arm = test::abb_arms()[0];
  const Joints q{0.3, 0.4, deg2rad(-200), 0.5, 0.6, 0.7};
  const auto pick = inverse_nearest(arm.p, arm.lim, forward(arm.p, q), q);
  ASSERT_TRUE(pick);
  EXPECT_NEAR(pick->q[2], deg2rad(-200), 1e-9);
  EXPECT_LT(dist(pick->q, q), 1e-7);
}

TEST(KinSelect, OutOfLimitBranchRefused) {
  // IRB 6700 axis 2 stops at +85 deg: the pose of q2 = +100 deg has no
  // in-limit solution on its own branch.
  const test::Arm arm = test::abb_arms()[1];
  const Joints q{0.0, deg2rad(100), deg2rad(-20), 0.2, 0.5, 0.1};
  const Pose target = forward(arm.p, q);
  const IkSolutions all = inverse(arm.p, target);
  int own = -1;
  for (int b = 0; b < kBranchCount; ++b)
    if (all.valid[static_cast<std::size_t>(b)] &&
        test::joints_diff_mod_2pi(all.q[static_cast<std::size_t>(b)], q) < 1e-9)
      own = b;
  ASSERT_GE(own, 0);
  EXPECT_FALSE(inverse_branch(arm.p, arm.lim, target, own, q).has_value());
  const auto pick = inverse_nearest(arm.p, arm.lim, target, q);
  if (pick) {
    EXPECT_NE(pick->branch, own);
    EXPECT_TRUE(arm.lim.contains(pick->q));
  }
  // With the limit widened, the branch comes back.
  JointLimits wide = arm.lim;
  wide.max[1] = deg2rad(120);
  ASSERT_TRUE(inverse_branch(arm.p, wide, target, own, q).has_value());
}

TEST(KinSelect, SolutionOnTheLimitIsAccepted) {
  const test::Arm arm = test::abb_arms()[1];
  Joints q{deg2rad(170), deg2rad(-65), deg2rad(70), deg2rad(300), deg2rad(130), deg2rad(-360)};
  const auto pick = inverse_nearest(arm.p, arm.lim, forward(arm.p, q), q);
  ASSERT_TRUE(pick);
  EXPECT_TRUE(arm.lim.contains(pick->q));
  EXPECT_LT(dist(pick->q, q), 1e-7);
}

TEST(KinSelect, UnreachableAndBadBranch) {
  const test::Arm arm = test::abb_arms()[0];
  Pose far = forward(arm.p, Joints{});
  far.t.x() += 1000;
  EXPECT_FALSE(inverse_nearest(arm.p, arm.lim, far, Joints{}).has_value());
  for (int b = 0; b < kBranchCount; ++b) {
    EXPECT_FALSE(inverse_branch(arm.p, arm.lim, far, b, Joints{}));
  }
  const Pose home = forward(arm.p, Joints{});
  EXPECT_TRUE(inverse_branch(arm.p, arm.lim, home, 0, Joints{}));
  EXPECT_FALSE(inverse_branch(arm.p, arm.lim, home, -1, Joints{}));
  EXPECT_FALSE(inverse_branch(arm.p, arm.lim, home, 8, Joints{}));
}

TEST(KinSelect, JustInsideReachAcceptedWithinLimits) {
  // Arm stretched straight up (q2 = 0, q3 = -90 deg - atan2(a2, c3)): the wrist
  // centre at c2 + k above axis 2. At the boundary: refused; 0.01 mm inside:
  // an in-limit solution.
  for (const auto& arm : test::abb_arms()) {
    const double k = std::hypot(arm.p.c3, arm.p.a2);
    Pose e;
    e.R = Mat3::Identity();  // flange up
    e.t = Vec3(arm.p.a1, 0, arm.p.c1 + arm.p.c2 + k + arm.p.c4);
    EXPECT_FALSE(inverse_nearest(arm.p, arm.lim, e, Joints{})) << arm.name;
    e.t.z() -= 0.01;
    const auto pick = inverse_nearest(arm.p, arm.lim, e, Joints{});
    ASSERT_TRUE(pick) << arm.name;
    EXPECT_NEAR(pick->q[1], 0.0, 1e-2);
    EXPECT_NEAR(pick->q[2], -kPi / 2 - std::atan2(arm.p.a2, arm.p.c3), 1e-2);
    EXPECT_LT(test::pos_err(forward(arm.p, pick->q), e), 1e-9);
    EXPECT_LT(test::rot_err(forward(arm.p, pick->q), e), 1e-9);
  }
}

}  // namespace
}  // namespace ovicut::kin
