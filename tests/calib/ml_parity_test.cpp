// Parity with the maximum-likelihood estimate in ctest (the
// benchmark has the full table). 24 simulated cells, n = 50, 0.05 deg /
// 0.1 mm per pose; robust with its prior right, 10x too small and 10x too
// large (the noise is estimated from the data); clean and with 10 % gross
// outliers; the prior's ratio wrong too (rotation 10x too small and
// translation 10x too large, and the reverse). The mean
// error over the cells (rotation and translation, each the mean over X, Y,
// Z) must be within 2 % of the ML reference's (issue 12), which is given the
// true noise, the truth as start and the inliers only. 24 cells, not 8: the
// ratio's own scatter over 8 cells is about 2 %.
#include <gtest/gtest.h>

#include <cstdio>

#include "algo/calib/robust.hpp"
#include "ml_reference.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

struct Err {
  double rot = 0, mm = 0;
};
Err mean_err(const Estimate& e, const Estimate& t) {
  const Pose* a[3] = {&e.X, &e.Y, &e.Z};
  const Pose* b[3] = {&t.X, &t.Y, &t.Z};
  Err r;
  for (int k = 0; k < 3; ++k) {
    r.rot += test::rot_err_deg(*a[k], *b[k]) / 3;
    r.mm += test::trans_err_mm(*a[k], *b[k]) / 3;
  }
  return r;
}

void parity(double outliers) {
  constexpr int kCells = 24;
  constexpr std::size_t kN = 50;
  const NoiseModel truth_noise{deg2rad(0.05), 0.1};
  Err ml;
  constexpr int kPriors = 5;
  Err rob[kPriors];
  const double prior_scale[kPriors][2] = {{1, 1}, {0.1, 0.1}, {10, 10}, {0.1, 10}, {10, 0.1}};
  const int priors = kPriors;
  std::size_t missed = 0, planted = 0;
  for (int c = 0; c < kCells; ++c) {
    auto set = test::make_set(9100 + static_cast<std::uint64_t>(c) + (outliers > 0 ? 500 : 0), kN, 0.05, 0.1, outliers);
    ASSERT_TRUE(set);
    SampleSet inl;
    for (std::size_t i = 0; i < kN; ++i)
      if (!set->outlier[i]) inl.push_back(set->measured[i]);
    const Err em = mean_err(ml_reference(inl.span(), set->truth, truth_noise).est, set->truth);
    ml.rot += em.rot;
    ml.mm += em.mm;
    for (int p = 0; p < priors; ++p) {
      RobustOptions o;
      o.noise = {truth_noise.rot_rad * prior_scale[p][0], truth_noise.trans_mm * prior_scale[p][1]};
      auto r = solve_robust(set->measured.span(), o);
      ASSERT_TRUE(r) << r.error().message();
      const Err er = mean_err(r->est, set->truth);
      rob[p].rot += er.rot;
      rob[p].mm += er.mm;
      if (p == 0) {
        planted += set->outlier_count;
        for (std::size_t i = 0; i < kN; ++i)
          if (set->outlier[i] && !r->residuals[i].outlier) ++missed;
      }
    }
  }
  for (int p = 0; p < priors; ++p) {
    std::printf("%.0f %% outliers, prior x%.1f deg x%.1f mm: robust/ML rotation %.3f, translation %.3f\n",
                outliers * 100, prior_scale[p][0], prior_scale[p][1], rob[p].rot / ml.rot, rob[p].mm / ml.mm);
    EXPECT_LE(rob[p].rot, 1.02 * ml.rot) << "prior " << prior_scale[p][0] << " / " << prior_scale[p][1];
    EXPECT_LE(rob[p].mm, 1.02 * ml.mm) << "prior " << prior_scale[p][0] << " / " << prior_scale[p][1];
  }
  EXPECT_EQ(missed, 0u) << "of " << planted << " planted outliers";
}

TEST(CalibMlParity, CleanWithin2PercentWhateverThePrior) { parity(0.0); }
TEST(CalibMlParity, TenPercentOutliersWithin2PercentWhateverThePrior) { parity(0.1); }

}  // namespace
}  // namespace ovicut::calib
