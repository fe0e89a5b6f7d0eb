// Method paper: the gradient of Eq. (10), exact recovery from the
// closed-form start, the sign cases of Eq. (17), the run from identity.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "algo/calib/paper.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

using test::errors;
using test::make_set;

TEST(CalibPaper, GradientMatchesFiniteDifferences) {
  auto set = make_set(31, 15, 0.5, 1.0);
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> U(-1, 1);
  const std::array<double, 4> mu{1.0, 0.7, 1.3, 2.0};
  for (int trial = 0; trial < 5; ++trial) {
    PaperV v;
    v.X = Mat3::NullaryExpr([&] { return U(g); });
    v.Y = Mat3::NullaryExpr([&] { return U(g); });
    v.Z = Mat3::NullaryExpr([&] { return U(g); });
    const PaperV gr = paper_gradient(set->measured.span(), v, mu);
    Mat3* blocks[3] = {&v.X, &v.Y, &v.Z};
    const Mat3* grads[3] = {&gr.X, &gr.Y, &gr.Z};
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 9; ++k) {
        const double h = 1e-6, x0 = (*blocks[b])(k);
        (*blocks[b])(k) = x0 + h;
        const double fp = paper_objective(set->measured.span(), v, mu);
        (*blocks[b])(k) = x0 - h;
        const double fm = paper_objective(set->measured.span(), v, mu);
        (*blocks[b])(k) = x0;
        EXPECT_NEAR((fp - fm) / (2 * h), (*grads[b])(k), 1e-6 * std::max(1.0, std::fabs((*grads[b])(k))))
            << "block " << b << " entry " << k;
      }
  }
}

TEST(CalibPaper, NoiseFreeFromClosedFormRecovers) {
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    auto set = make_set(seed, seed % 2 ? 10 : 30, 0, 0, 0, seed % 4 == 0 ? 30 : 5, 50);
    ASSERT_TRUE(set) << seed;
    PaperOptions o;
    o.init = PaperInit::ClosedForm;
    // The closed-form rotations are good to ~1e-9 rad; the default gradient
    // tolerance (1e-10) stops there (~1e-7 mm through 2.7 m lever arms), so
    // exact recovery asks for a tighter one.
    o.tolerance = 1e-14;
    auto r = solve_paper(set->exact.span(), o);
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_TRUE(r->converged) << seed;
    const auto e = errors(r->est, set->truth);
    EXPECT_LT(deg2rad(e.rot_deg), 1e-9) << seed;
    EXPECT_LT(e.trans_mm, 1e-9) << seed;
  }
}

// Eq. (17): (-R_X, -R_Y, R_Z), (-R_X, R_Y, -R_Z), (R_X, -R_Y, -R_Z) also zero
// the rotation objective; the sign step must bring each back to the truth.
TEST(CalibPaper, SignCasesOfEq17AreResolved) {
  auto set = make_set(41, 20, 0, 0);
  const Estimate& t = set->truth;
  const int signs[3][3] = {{-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}};
  for (const auto& sg : signs) {
    PaperOptions o;
    o.init = PaperInit::Given;
    o.given_RX = sg[0] * t.X.R;
    o.given_RY = sg[1] * t.Y.R;
    o.given_RZ = sg[2] * t.Z.R;
    // The start is a minimum of Eq. (10): the iteration stops at once.
    EXPECT_LT(paper_objective(set->exact.span(), {o.given_RX, o.given_RY, o.given_RZ}, o.mu), 1e-20);
    auto r = solve_paper(set->exact.span(), o);
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_TRUE(r->converged);
    EXPECT_EQ(r->iterations, 0);
    const auto e = errors(r->est, t);
    EXPECT_LT(deg2rad(e.rot_deg), 1e-9);
    EXPECT_LT(e.trans_mm, 1e-9);
  }
}

// The paper gives no start; from identity the run is measured and reported,
// converged or not (docs/bench-calib.md has the figures).
TEST(CalibPaper, FromIdentityIsMeasuredAndReported) {
  int converged = 0, accurate = 0, runs = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    auto set = make_set(seed, 30, 0, 0);
    PaperOptions o;
    auto r = solve_paper(set->exact.span(), o);
    ASSERT_TRUE(r) << r.error().message();
    ++runs;
    EXPECT_TRUE(std::isfinite(r->gradient_norm));
    EXPECT_LE(r->iterations, o.max_iterations);
    if (r->converged) {
      ++converged;
      EXPECT_LT(r->gradient_norm, o.tolerance);
    } else {
      EXPECT_EQ(r->iterations, o.max_iterations);
      EXPECT_GE(r->gradient_norm, o.tolerance);
    }
    const auto e = errors(r->est, set->truth);
    if (e.rot_deg < 1e-6 && e.trans_mm < 1e-6) ++accurate;
    std::printf("paper from identity, cell %llu: %s after %d epochs, |grad| %.3g, error %.3g deg %.3g mm\n",
                static_cast<unsigned long long>(seed), r->converged ? "converged" : "NOT converged", r->iterations,
                r->gradient_norm, e.rot_deg, e.trans_mm);
  }
  std::printf("paper from identity: %d of %d converged, %d of %d accurate to 1e-6\n", converged, runs, accurate, runs);
  EXPECT_EQ(runs, 10);
}

TEST(CalibPaper, StandardBarzilaiBorweinOptionRuns) {
  auto set = make_set(8, 30, 0, 0);
  PaperOptions o;
  o.init = PaperInit::ClosedForm;
  o.step = StepRule::BarzilaiBorwein;
  auto r = solve_paper(set->exact.span(), o);
  ASSERT_TRUE(r);
  EXPECT_LT(errors(r->est, set->truth).trans_mm, 1e-9);
}

TEST(CalibPaper, NoisyFromClosedFormIsReasonable) {
  auto set = make_set(9, 50, 0.05, 0.1);
  PaperOptions o;
  o.init = PaperInit::ClosedForm;
  auto r = solve_paper(set->measured.span(), o);
  ASSERT_TRUE(r) << r.error().message();
  const auto e = errors(r->est, set->truth);
  EXPECT_LT(e.rot_deg, 0.2);
  EXPECT_LT(e.trans_mm, 10.0);
  EXPECT_TRUE(r->outliers.empty());
}

TEST(CalibPaper, RefusesTooFewSamples) {
  auto set = make_set(3, 2, 0, 0);
  auto r = solve_paper(set->exact.span(), PaperOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, CalibErrorCode::TooFewSamples);
}

}  // namespace
}  // namespace ovicut::calib
