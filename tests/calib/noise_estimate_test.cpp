// The noise levels estimated with X, Y, Z, outliers judged against
// them, and the model check that says when the residuals do not fit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "algo/calib/model_check.hpp"
#include "algo/calib/robust.hpp"
#include "algo/calib/so3.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

TEST(CalibNoiseEstimate, RecoveredWhateverThePrior) {
  auto set = test::make_set(4242, 300, 0.1, 0.2);
  ASSERT_TRUE(set);
  const double priors[5][2] = {{0.1, 0.2}, {0.01, 0.02}, {1.0, 2.0}, {1.0, 0.02}, {0.01, 2.0}};
  for (const auto& p : priors) {
    RobustOptions o;
    o.noise = {deg2rad(p[0]), p[1]};
    auto r = solve_robust(set->measured.span(), o);
    ASSERT_TRUE(r) << r.error().message();
    std::printf("prior %.2f deg / %.2f mm: estimated %.4f +- %.4f deg, %.4f +- %.4f mm, %d iterations\n", p[0], p[1],
                r->noise.rot_deg, r->noise.rot_deg_std, r->noise.trans_mm, r->noise.trans_mm_std, r->iterations);
    EXPECT_TRUE(r->noise.estimated);
    EXPECT_TRUE(r->converged);
    // Within 4 of its own standard deviations of the truth, and that
    // standard deviation a few per cent (300 samples).
    EXPECT_NEAR(r->noise.rot_deg, 0.1, 4 * r->noise.rot_deg_std);
    EXPECT_NEAR(r->noise.trans_mm, 0.2, 4 * r->noise.trans_mm_std);
    EXPECT_LT(r->noise.rot_deg_std, 0.1 * r->noise.rot_deg);
    EXPECT_LT(r->noise.trans_mm_std, 0.15 * r->noise.trans_mm);
    EXPECT_NEAR(r->variance_factor, 1.0, 0.05);
  }
}

TEST(CalibNoiseEstimate, NoiseFreeDataGiveANegligibleEstimate) {
  auto set = test::make_set(4243, 40, 0.05, 0.1);
  ASSERT_TRUE(set);
  auto r = solve_robust(set->exact.span(), RobustOptions{});
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_LT(r->noise.rot_deg, 1e-3);
  EXPECT_LT(r->noise.trans_mm, 1e-3);
  EXPECT_LT(test::errors(r->est, set->truth).rot_deg, 1e-6);
}

void false_rejections(double prior_deg, double prior_mm) {
  // The threshold is the chi^2(6) 99.9 % quantile: ~0.1 % of clean samples.
  std::size_t rejected = 0, total = 0;
  for (std::uint64_t c = 0; c < 20; ++c) {
    auto set = test::make_set(4300 + c, 100, 0.05, 0.1);
    ASSERT_TRUE(set);
    RobustOptions o;
    o.noise = {deg2rad(prior_deg), prior_mm};
    auto r = solve_robust(set->measured.span(), o);
    ASSERT_TRUE(r) << r.error().message();
    rejected += r->outliers.size();
    total += set->measured.size();
  }
  std::printf("clean data: %zu of %zu samples rejected (0.1 %% expected: %.1f)\n", rejected, total,
              0.001 * static_cast<double>(total));
  EXPECT_LE(rejected, 8u);
}

TEST(CalibNoiseEstimate, FewFalseRejectionsOnCleanData) { false_rejections(0.05, 0.1); }
TEST(CalibNoiseEstimate, FewFalseRejectionsOnCleanDataPriorTooSmall) { false_rejections(0.005, 0.01); }
TEST(CalibNoiseEstimate, FewFalseRejectionsOnCleanDataTranslationPriorTooLarge) { false_rejections(0.005, 1.0); }
// The prior's ratio 100x off the other way: before the variance update let
// a component with a small redundancy share move (it froze below 0.5), this
// rejected 230 of 2000 clean samples.
TEST(CalibNoiseEstimate, FewFalseRejectionsOnCleanDataRotationPriorTooLarge) { false_rejections(0.5, 0.01); }

TEST(CalibModelCheck, CleanDataAreConsistent) {
  auto set = test::make_set(4400, 150, 0.05, 0.1);
  ASSERT_TRUE(set);
  RobustOptions o;
  o.noise = {deg2rad(0.05), 0.1};
  auto r = solve_robust(set->measured.span(), o);
  ASSERT_TRUE(r);
  const ModelCheck c = check_model(set->measured.span(), *r);
  std::printf("clean: prior f %.3f (band %.3f), tail %zu (%.1f), corr %.3f %.3f (limit %.3f)\n",
              c.prior_variance_factor, c.prior_band, c.tail_count, c.tail_expected, c.corr_robot1, c.corr_robot2,
              c.corr_limit);
  EXPECT_TRUE(c.prior_consistent);
  EXPECT_TRUE(c.consistent());
}

TEST(CalibModelCheck, WrongPriorIsReported) {
  auto set = test::make_set(4401, 150, 0.05, 0.1);
  ASSERT_TRUE(set);
  RobustOptions o;
  o.noise = {deg2rad(0.5), 1.0};
  auto r = solve_robust(set->measured.span(), o);
  ASSERT_TRUE(r);
  const ModelCheck c = check_model(set->measured.span(), *r);
  EXPECT_FALSE(c.prior_consistent);
  EXPECT_LT(c.prior_variance_factor, 0.1);
  EXPECT_TRUE(c.consistent());  // the fitted model still explains the residuals
}

TEST(CalibModelCheck, KinematicErrorOfRobot1StandsOut) {
  auto set = test::make_set(4402, 150, 0.02, 0.05);
  ASSERT_TRUE(set);
  // Robot 1 reports its flange with an error that varies smoothly over its
  // workspace (as a joint offset or a link-length error does).
  for (auto& s : set->measured) {
    const Vec3 t = s.A.t / 300.0;
    const Vec3 w = deg2rad(0.3) * Vec3(std::sin(t.x()), std::cos(t.y()), std::sin(t.z()));
    s.A.R = s.A.R * so3_exp(w);
    s.A.t += 1.0 * Vec3(std::cos(t.z()), std::sin(t.x()), std::cos(t.y()));
  }
  auto r = solve_robust(set->measured.span(), RobustOptions{});
  ASSERT_TRUE(r) << r.error().message();
  const ModelCheck c = check_model(set->measured.span(), *r);
  std::printf("kinematic error: corr robot 1 %.3f, robot 2 %.3f (limit %.3f), tail z %.1f\n", c.corr_robot1,
              c.corr_robot2, c.corr_limit, c.tail_z);
  EXPECT_GT(c.corr_robot1, c.corr_limit);
  EXPECT_FALSE(c.pose_consistent);
  EXPECT_FALSE(c.consistent());
}

}  // namespace
}  // namespace ovicut::calib
