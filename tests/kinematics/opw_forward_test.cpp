// Forward kinematics against the zero-pose table of spec robots.md and poses
// worked out by hand.
#include <gtest/gtest.h>

#include "kin_test_util.hpp"

namespace ovicut::kin {
namespace {

constexpr double kTol = 1e-9;

void expect_vec(const Vec3& got, const Vec3& want) {
  EXPECT_NEAR(got.x(), want.x(), kTol);
  EXPECT_NEAR(got.y(), want.y(), kTol);
  EXPECT_NEAR(got.z(), want.z(), kTol);
}

Mat3 ry90() {
  Mat3 r;
  r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  return r;
}

TEST(KinForward, Irb1600ZeroPose) {
  const OpwParameters p = irb1600_10_145_parameters();
  const Joints z{};
  const Pose e = forward(p, z);
  expect_vec(e.t, {815, 0, 1186.5});
  expect_vec(wrist_centre(p, z), {750, 0, 1186.5});
  EXPECT_LT((e.R - ry90()).cwiseAbs().maxCoeff(), kTol) << e.R;
}

TEST(KinForward, Irb6700ZeroPose) {
  const OpwParameters p = irb6700_200_260_parameters();
  const Joints z{};
  const Pose e = forward(p, z);
  expect_vec(e.t, {1662.5, 0, 2105});
  expect_vec(wrist_centre(p, z), {1462.5, 0, 2105});
  EXPECT_LT((e.R - ry90()).cwiseAbs().maxCoeff(), kTol) << e.R;
}

TEST(KinForward, FlangeZAlongBaseXAtZero) {
  for (const auto& arm : test::abb_arms()) {
    const Pose e = forward(arm.p, Joints{});
    expect_vec(e.R.col(2), {1, 0, 0});   // z_E: away from the robot
    expect_vec(e.R.col(0), {0, 0, -1});  // x_E: down
    expect_vec(e.R.col(1), {0, 1, 0});
  }
}

TEST(KinForward, Axis1TurnsTheArmAboutZ) {
  const OpwParameters p = irb1600_10_145_parameters();
  const Pose e = forward(p, {deg2rad(90), 0, 0, 0, 0, 0});
  expect_vec(e.t, {0, 815, 1186.5});
  expect_vec(e.R.col(2), {0, 1, 0});
}

TEST(KinForward, Axis2ForwardTiltsUpperArm) {
  // q2 = +90 deg: the upper arm lies forward along +x, the forearm points down.
  const OpwParameters p = irb1600_10_145_parameters();
  const Joints q{0, deg2rad(90), 0, 0, 0, 0};
  expect_vec(wrist_centre(p, q), {150 + 700, 0, 486.5 - 600});
  expect_vec(forward(p, q).R.col(2), {0, 0, -1});
}

TEST(KinForward, Axis3UpRaisesForearm) {
  // q3 = -90 deg is the paper's zero: forearm straight up over the upper arm.
  const OpwParameters p = irb6700_200_260_parameters();
  const Joints q{0, 0, deg2rad(-90), 0, 0, 0};
  expect_vec(wrist_centre(p, q), {320 - 200, 0, 780 + 1125 + 1142.5});
  expect_vec(forward(p, q).t, {320 - 200, 0, 780 + 1125 + 1142.5 + 200});
}

TEST(KinForward, Axis5TiltsFlangeDown) {
  // q5 = +90 deg at the zero pose turns the flange to point down (-z).
  const OpwParameters p = irb1600_10_145_parameters();
  const Pose e = forward(p, {0, 0, 0, 0, deg2rad(90), 0});
  expect_vec(e.t, {750, 0, 1186.5 - 65});
  expect_vec(e.R.col(2), {0, 0, -1});
}

TEST(KinForward, RotationIsOrthonormal) {
  std::mt19937_64 rng(7);
  for (const auto& arm : test::abb_arms()) {
    for (int n = 0; n < 200; ++n) {
      const Pose e = forward(arm.p, test::random_joints(rng, arm.lim));
      EXPECT_LT((e.R * e.R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(e.R.determinant(), 1.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace ovicut::kin
