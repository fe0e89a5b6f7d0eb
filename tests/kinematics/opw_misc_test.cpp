// reach_mm, robconf, motion_time_s, and the robot models against robots.md.
#include <gtest/gtest.h>

#include <limits>

#include "kin_test_util.hpp"

namespace ovicut::kin {
namespace {

TEST(KinMisc, ReachMm) {
  EXPECT_DOUBLE_EQ(reach_mm(irb1600_10_145_parameters()), 150 + 700 + 600);
  EXPECT_NEAR(reach_mm(irb6700_200_260_parameters()), 320 + 1125 + std::sqrt(1142.5 * 1142.5 + 200 * 200), 1e-9);
  EXPECT_NEAR(reach_mm(irb6700_200_260_parameters()), 2605, 1.0);
}

TEST(KinMisc, ModelsMatchSpec) {
  const OpwParameters a = irb1600_10_145_parameters();
  EXPECT_EQ(a.c1, 486.5);
  EXPECT_EQ(a.c4, 65);
  EXPECT_NEAR(a.offsets[2], deg2rad(-90), 1e-15);
  const OpwParameters b = irb6700_200_260_parameters();
  EXPECT_EQ(b.a2, -200);
  EXPECT_EQ(b.c3, 1142.5);
  EXPECT_NEAR(irb1600_10_145_limits().min[2], deg2rad(-245), 1e-15);
  EXPECT_NEAR(irb1600_10_145_limits().max[1], deg2rad(150), 1e-15);
  EXPECT_NEAR(irb6700_200_260_limits().max[5], deg2rad(360), 1e-15);
  EXPECT_NEAR(irb6700_200_260_limits().min[3], deg2rad(-300), 1e-15);
  EXPECT_NEAR(irb1600_10_145_speeds()[5], deg2rad(460), 1e-15);
  EXPECT_NEAR(irb6700_200_260_speeds()[4], deg2rad(150), 1e-15);
}

TEST(KinMisc, RobconfQuadrants) {
  EXPECT_EQ(robconf(Joints{}, 0), (std::array<int, 4>{0, 0, 0, 0}));
  const Joints q{deg2rad(100), 0, 0, deg2rad(-200), deg2rad(30), deg2rad(370)};
  EXPECT_EQ(robconf(q, 0), (std::array<int, 4>{1, -3, 4, 0}));
  const Joints r{deg2rad(-10), 0, 0, deg2rad(-90.5), 0, deg2rad(-0.1)};
  EXPECT_EQ(robconf(r, 0), (std::array<int, 4>{-1, -2, -1, 0}));
  const Joints s{deg2rad(179), 0, 0, deg2rad(89.9), 0, deg2rad(-359)};
  EXPECT_EQ(robconf(s, 0), (std::array<int, 4>{1, 0, -4, 0}));
}

TEST(KinMisc, RobconfCfxFromBranch) {
  // cfx = 4 * behind axis 1 + 2 * behind lower arm + axis 5 negative.
  const Joints z{};
  EXPECT_EQ(robconf(z, 0)[3], 0);
  EXPECT_EQ(robconf(z, kBranchWristFlip)[3], 1);
  EXPECT_EQ(robconf(z, kBranchElbowDown)[3], 2);
  EXPECT_EQ(robconf(z, kBranchShoulderBack)[3], 4);
  EXPECT_EQ(robconf(z, 3)[3], 6);
  EXPECT_EQ(robconf(z, 5)[3], 5);
  EXPECT_EQ(robconf(z, 7)[3], 7);
}

TEST(KinMisc, RobconfOfKnownPoses) {
  // A typical working pose of the cutting robot: front, elbow up, q5 > 0.
  const test::Arm arm = test::abb_arms()[1];
  const Joints work{deg2rad(20), deg2rad(30), deg2rad(-10), deg2rad(95), deg2rad(40), deg2rad(-100)};
  const auto pick = inverse_nearest(arm.p, arm.lim, forward(arm.p, work), work);
  ASSERT_TRUE(pick);
  EXPECT_EQ(robconf(pick->q, pick->branch), (std::array<int, 4>{0, 1, -2, 0}));
  // Same arm, q5 negative: cfx 1.
  Joints flip = work;
  flip[4] = deg2rad(-40);
  const auto pf = inverse_nearest(arm.p, arm.lim, forward(arm.p, flip), flip);
  ASSERT_TRUE(pf);
  EXPECT_EQ(robconf(pf->q, pf->branch)[3], 1);
  // IRB 1600 with axis 3 at -200 deg: the forearm folded back behind the
  // lower arm (cfx bit 1).
  const test::Arm a16 = test::abb_arms()[0];
  const Joints back{0.2, deg2rad(60), deg2rad(-200), 0.3, 0.5, 0.1};
  const auto pb = inverse_nearest(a16.p, a16.lim, forward(a16.p, back), back);
  ASSERT_TRUE(pb);
  EXPECT_EQ(robconf(pb->q, pb->branch)[3], 2);
}

TEST(KinMisc, MotionTime) {
  const Joints z{};
  EXPECT_EQ(motion_time_s(z, z, irb6700_200_260_speeds()), 0.0);
  const Joints q1{deg2rad(110), 0, 0, 0, 0, 0};
  EXPECT_NEAR(motion_time_s(z, q1, irb6700_200_260_speeds()), 1.0, 1e-12);
  // Slowest axis decides; direction does not matter.
  const Joints a{0.5, -2.0, 0, 0, 0, 0.1};
  const Joints speed{1, 4, 1, 1, 1, 1};
  EXPECT_NEAR(motion_time_s(a, z, speed), 0.5, 1e-15);
  EXPECT_NEAR(motion_time_s(z, a, speed), 0.5, 1e-15);
  const Joints b{0, 0, 0, 0, 0, 3.0};
  EXPECT_NEAR(motion_time_s(z, b, speed), 3.0, 1e-15);
  // A standing axis may have no speed; a moving one may not.
  const Joints stalled{1, 1, 0, 1, 1, 1};
  EXPECT_NEAR(motion_time_s(z, a, stalled), 2.0, 1e-15);
  const Joints c{0, 0, 0.1, 0, 0, 0};
  EXPECT_EQ(motion_time_s(z, c, stalled), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace ovicut::kin
