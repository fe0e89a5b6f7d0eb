// The sample-set generator: consistent, reachable, in the scanner's range,
// noise and outliers as asked.
#include <gtest/gtest.h>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

TEST(CalibSim, ExactSamplesSatisfyAxbYczAndAreReachable) {
  auto set = test::make_set(1, 60, 0, 0);
  ASSERT_TRUE(set);
  ASSERT_EQ(set->exact.size(), 60u);
  const auto p1 = kin::irb1600_10_145_parameters(), p2 = kin::irb6700_200_260_parameters();
  const auto l1 = kin::irb1600_10_145_limits(), l2 = kin::irb6700_200_260_limits();
  for (const Sample& s : set->exact) {
    const Pose P = s.A * set->truth.X * s.B, Q = set->truth.Y * s.C * set->truth.Z;
    EXPECT_LT((P.matrix() - Q.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_TRUE(kin::inverse_nearest(p1, l1, s.A, Joints{}).has_value());
    EXPECT_TRUE(kin::inverse_nearest(p2, l2, s.C, Joints{}).has_value());
    // Target in front of the scanner, 400..900 mm.
    EXPECT_GT(s.B.t.z(), 400);
    EXPECT_LT(s.B.t.norm(), 900);
  }
}

TEST(CalibSim, NoiseAndOutliersAsAsked) {
  auto set = test::make_set(2, 200, 0.1, 0.2, 0.1);
  ASSERT_TRUE(set);
  EXPECT_EQ(set->outlier_count, 20u);
  double s2r = 0, s2t = 0;
  int m = 0;
  for (std::size_t i = 0; i < 200; ++i) {
    const Sample &a = set->measured[i], &b = set->exact[i];
    s2r += so3_log(b.A.R.transpose() * a.A.R).squaredNorm() + so3_log(b.C.R.transpose() * a.C.R).squaredNorm();
    s2t += (a.A.t - b.A.t).squaredNorm() + (a.C.t - b.C.t).squaredNorm();
    m += 6;
    const double bdeg = test::rot_err_deg(a.B, b.B), bmm = test::trans_err_mm(a.B, b.B);
    if (set->outlier[i]) {
      EXPECT_GT(bdeg, 4.5);
      EXPECT_LT(bdeg, 15.6);
      EXPECT_GT(bmm, 29);
      EXPECT_LT(bmm, 81.5);
    } else {
      EXPECT_LT(bdeg, 0.7);
    }
  }
  EXPECT_NEAR(rad2deg(std::sqrt(s2r / m)), 0.1, 0.01);
  EXPECT_NEAR(std::sqrt(s2t / m), 0.2, 0.02);
}

TEST(CalibSim, DeterministicForASeed) {
  auto a = test::make_set(5, 20, 0.05, 0.1, 0.1), b = test::make_set(5, 20, 0.05, 0.1, 0.1);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(a->measured[i].B.matrix(), b->measured[i].B.matrix());
}

}  // namespace
}  // namespace ovicut::calib
