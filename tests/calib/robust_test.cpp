// Method robust: exact recovery, noise-consistent accuracy and uncertainty,
// outlier rejection, degeneracy and input refusals.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "algo/calib/residual_model.hpp"
#include "algo/calib/robust.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

using test::errors;
using test::make_set;

TEST(CalibRobust, NoiseFreeRecoveryManyCells) {
  int cells = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const std::size_t n = seed % 3 == 0 ? 10 : (seed % 3 == 1 ? 17 : 40);
    // Some cells far from the nominal geometry (any rotation of X and Z).
    auto set = make_set(seed, n, 0, 0, 0, seed % 4 == 0 ? 30 : 5, 50);
    ASSERT_TRUE(set) << seed;
    auto r = solve_robust(set->exact.span(), RobustOptions{});
    ASSERT_TRUE(r) << r.error().message();
    const auto e = errors(r->est, set->truth);
    EXPECT_LT(deg2rad(e.rot_deg), 1e-9) << "seed " << seed;
    EXPECT_LT(e.trans_mm, 1e-9) << "seed " << seed;
    EXPECT_TRUE(r->outliers.empty());
    EXPECT_EQ(r->samples_used, n);
    EXPECT_LT(r->rms_trans_mm, 1e-9);
    ++cells;
  }
  EXPECT_EQ(cells, 24);
}

// Every error component against the reported standard deviation: the
// normalised errors must look like N(0, 1) over many cells (the reported
// uncertainty is neither optimistic nor grossly pessimistic), and the errors
// must be of the size the noise implies.
TEST(CalibRobust, NoisyRecoveryWithinReportedUncertainty) {
  double sum_z2 = 0;
  int count = 0;
  double max_abs_z = 0;
  for (std::uint64_t seed = 100; seed < 130; ++seed) {
    auto set = make_set(seed, 50, 0.05, 0.1);
    ASSERT_TRUE(set);
    RobustOptions o;
    o.noise = {deg2rad(0.05), 0.1};
    auto r = solve_robust(set->measured.span(), o);
    ASSERT_TRUE(r) << r.error().message();
    const Pose* est[3] = {&r->est.X, &r->est.Y, &r->est.Z};
    const Pose* tru[3] = {&set->truth.X, &set->truth.Y, &set->truth.Z};
    const PoseStd* sd[3] = {&r->std_X, &r->std_Y, &r->std_Z};
    for (int k = 0; k < 3; ++k) {
      const Vec3 dr = rad2deg(1.0) * so3_log(tru[k]->R.transpose() * est[k]->R);
      const Vec3 dt = est[k]->t - tru[k]->t;
      for (int a = 0; a < 3; ++a) {
        const double z1 = dr(a) / sd[k]->rot_deg(a), z2 = dt(a) / sd[k]->trans_mm(a);
        sum_z2 += z1 * z1 + z2 * z2;
        max_abs_z = std::max({max_abs_z, std::fabs(z1), std::fabs(z2)});
        count += 2;
      }
      // Bound from the noise: with 50 samples at 0.05 deg, errors far below the per-pose noise times 3.
      EXPECT_LT(dr.norm(), 0.15);
      EXPECT_LT(dt.norm(), 5.0);
    }
    // The noise model is the true one: the variance factor is about 1.
    EXPECT_GT(r->variance_factor, 0.6);
    EXPECT_LT(r->variance_factor, 1.5);
  }
  const double mean_z2 = sum_z2 / count;
  EXPECT_GT(mean_z2, 0.6);
  EXPECT_LT(mean_z2, 1.6);
  EXPECT_LT(max_abs_z, 5.5);
}

TEST(CalibRobust, OutliersAreFoundAndListed) {
  std::size_t planted = 0, found = 0, false_pos = 0;
  for (std::uint64_t seed = 200; seed < 215; ++seed) {
    auto set = make_set(seed, 50, 0.05, 0.1, 0.10);
    ASSERT_TRUE(set);
    auto clean = make_set(seed, 50, 0.05, 0.1, 0.0);
    auto r = solve_robust(set->measured.span(), RobustOptions{});
    ASSERT_TRUE(r) << r.error().message();
    planted += set->outlier_count;
    for (std::uint16_t i : r->outliers) {
      if (set->outlier[i])
        ++found;
      else
        ++false_pos;
      EXPECT_TRUE(r->residuals[i].outlier);
    }
    // The estimate is not spoilt: close to the clean data's.
    auto rc = solve_robust(clean->measured.span(), RobustOptions{});
    ASSERT_TRUE(rc);
    const auto e = errors(r->est, set->truth), ec = errors(rc->est, set->truth);
    EXPECT_LT(e.rot_deg, 3 * ec.rot_deg + 0.01) << seed;
    EXPECT_LT(e.trans_mm, 3 * ec.trans_mm + 0.2) << seed;
    EXPECT_EQ(r->samples_used + r->outliers.size(), 50u);
  }
  EXPECT_EQ(planted, 15u * 5u);
  EXPECT_GE(static_cast<double>(found), 0.9 * static_cast<double>(planted));
  EXPECT_LE(false_pos, 3u);
}

// All rotations of A (and C) about one axis: X and Y can turn together about
// it, so the set cannot determine them.
std::unique_ptr<SampleSet> one_axis_set(double noise_deg, double noise_mm) {
  auto cell = sim::random_cell(7, 10, 30);
  auto s = std::make_unique<SampleSet>();
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N(0, 1);
  auto noisy = [&](const Pose& p) {
    return Pose{p.R * so3_exp(deg2rad(noise_deg) * Vec3(N(g), N(g), N(g))), p.t + noise_mm * Vec3(N(g), N(g), N(g))};
  };
  for (int i = 0; i < 30; ++i) {
    const Pose A{so3_exp(Vec3(0, 0, 1.5 * U(g))), Vec3(600 + 100 * U(g), 200 * U(g), 1000 + 200 * U(g))};
    const Pose C{so3_exp(Vec3(0, 0, 1.5 * U(g))) * so3_exp(Vec3(0, kPi / 2, 0)),
                 Vec3(1200 + 100 * U(g), 200 * U(g), 1000 + 200 * U(g))};
    const Pose B = cell.X.inverse() * A.inverse() * cell.Y * C * cell.Z;
    s->push_back(Sample{noisy(A), noisy(B), noisy(C)});
  }
  return s;
}

TEST(CalibRobust, DegenerateSetIsRefused) {
  for (double noise : {0.0, 0.05, 0.2}) {
    auto s = one_axis_set(noise, noise * 2);
    auto r = solve_robust(s->span(), RobustOptions{});
    ASSERT_FALSE(r) << "noise " << noise;
    EXPECT_EQ(r.error().code, CalibErrorCode::Degenerate);
    EXPECT_NE(r.error().message().find("degenerate"), std::string_view::npos) << r.error().message();
  }
  // The same construction with a second rotation axis is accepted.
  auto good = make_set(7, 30, 0.05, 0.1);
  EXPECT_TRUE(solve_robust(good->measured.span(), RobustOptions{}));
}

TEST(CalibRobust, RefusesTooFewSamplesAndBadNoise) {
  auto set = make_set(3, 9, 0, 0);
  auto r = solve_robust(set->exact.span(), RobustOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, CalibErrorCode::TooFewSamples);
  auto ok = make_set(3, 10, 0, 0);
  EXPECT_TRUE(solve_robust(ok->exact.span(), RobustOptions{}));
  RobustOptions bad;
  bad.noise.rot_rad = 0;
  auto r2 = solve_robust(ok->exact.span(), bad);
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.error().code, CalibErrorCode::InvalidOption);
}

TEST(CalibRobust, ResidualsReportedPerSample) {
  auto set = make_set(21, 30, 0.05, 0.1, 0.1);
  auto r = solve_robust(set->measured.span(), RobustOptions{});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->residuals.size(), 30u);
  double sr = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    const Vec6 raw = sample_residual(set->measured[i], r->est);
    EXPECT_NEAR(r->residuals[i].rot_deg, rad2deg(raw.head<3>().norm()), 1e-12);
    EXPECT_NEAR(r->residuals[i].trans_mm, raw.tail<3>().norm(), 1e-12);
    if (!r->residuals[i].outlier) sr += raw.tail<3>().squaredNorm();
    if (set->outlier[i]) {
      EXPECT_GT(r->residuals[i].rot_deg, 2.0);
    }
  }
  EXPECT_NEAR(r->rms_trans_mm, std::sqrt(sr / static_cast<double>(r->samples_used)), 1e-12);
}

}  // namespace
}  // namespace ovicut::calib
