// The accuracy harness: both shape families of sim/carcass at
// 0.1 and 0.3 mm scanner noise, planned and measured against the truth by
// the spec's definitions on the visible noise-free surface (accuracy.hpp).
// CI runs a fixed few seeds per family and noise; the full run (docs/planning.md):
//   OVICUT_ACCURACY_SEEDS=50 build/default/tests/plan/plan_accuracy_test
// prints the table (median, p95, max per landmark and cut, refusal rate).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "accuracy.hpp"

namespace ovicut {
namespace {

#ifdef OVICUT_SANITIZED
constexpr int kCiSeeds = 1;
#else
constexpr int kCiSeeds = 1;
#endif

int seeds() {
  const char* e = std::getenv("OVICUT_ACCURACY_SEEDS");
  return e ? std::max(1, std::atoi(e)) : kCiSeeds;
}

struct Case {
  int family;
  double noise;
};

// The goals, and the measured numbers: docs/planning.md. kCoverageMm: every
// visible point of a cut plane's slab within one waypoint spacing of the
// path, so a path stops at most that short of the visible edge and bridges
// no visible surface.
constexpr double kLandmarkMm = 1.0, kPlaneMm = 1.0, kPathMm = 1.5, kCoverageMm = 10.0;

class PlanAccuracy : public ::testing::TestWithParam<Case> {};

void print_table(const Case& c, const std::vector<test::AccuracySample>& v) {
  std::vector<std::vector<double>> cols(4 + 6 + 7 + 6);
  int refused = 0;
  for (const auto& s : v) {
    if (s.refused) {
      ++refused;
      continue;
    }
    for (std::size_t i = 0; i < 4; ++i) cols[i].push_back(s.landmark[i]);
    for (std::size_t i = 0; i < 6; ++i) cols[4 + i].push_back(s.plane[i]);
    for (std::size_t i = 0; i < 7; ++i) cols[10 + i].push_back(s.surf[i]);
    for (std::size_t i = 0; i < 6; ++i) cols[17 + i].push_back(s.gap[i]);
  }
  static const char* kNames[] = {"z_neck",  "z_foreleg", "z_hindleg", "centre (xy)", "plane 1", "plane 3",
                                 "plane 4", "plane 5",   "plane 6",   "plane 7",     "path 1",  "path 2",
                                 "path 3",  "path 4",    "path 5",    "path 6",      "path 7",  "gap 1",
                                 "gap 3",   "gap 4",     "gap 5",     "gap 6",       "gap 7"};
  std::printf("family %d, noise %.1f mm: %zu carcasses, %d refused\n", c.family, c.noise, v.size(), refused);
  std::printf("| error (mm) | median | p95 | max |\n| --- | --- | --- | --- |\n");
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const auto q = test::quantiles(cols[i]);
    std::printf("| %s | %.2f | %.2f | %.2f |\n", kNames[i], q.median, q.p95, q.max);
  }
}

TEST_P(PlanAccuracy, WithinTheSpecOrRefusedWithAReason) {
  const Case c = GetParam();
  std::vector<test::AccuracySample> v;
  const int n = seeds();
  for (int i = 0; i < n; ++i) {
    const auto seed = static_cast<std::uint64_t>(5000 + 37 * i + static_cast<int>(c.noise * 10));
    v.push_back(test::measure(c.family, seed, c.noise));
    const auto& s = v.back();
    SCOPED_TRACE("family " + std::to_string(c.family) + " seed " + std::to_string(seed));
    if (s.refused) {
      // a refusal names what is wrong (landmarks.support, a cut)
      std::printf("refused: family %d seed %llu noise %.1f: %s\n", c.family, static_cast<unsigned long long>(seed),
                  c.noise, s.reason.c_str());
      EXPECT_FALSE(s.reason.empty());
      continue;
    }
    for (std::size_t k = 0; k < 3; ++k) EXPECT_LE(s.landmark[k], kLandmarkMm) << "landmark " << k;
    EXPECT_LE(s.landmark[3], kLandmarkMm) << "centre line";
    for (std::size_t k = 0; k < 6; ++k) EXPECT_LE(s.plane[k], kPlaneMm) << "plane " << k;
    for (std::size_t k = 0; k < 7; ++k) EXPECT_LE(s.surf[k], kPathMm) << "cut " << k + 1;
    for (std::size_t k = 0; k < 6; ++k) EXPECT_LE(s.gap[k], kCoverageMm) << "coverage of cut plane " << k;
  }
  print_table(c, v);
}

INSTANTIATE_TEST_SUITE_P(FamiliesAndNoise, PlanAccuracy,
                         ::testing::Values(Case{1, 0.1}, Case{1, 0.3}, Case{2, 0.1}, Case{2, 0.3}), [](const auto& tp) {
                           return "family" + std::to_string(tp.param.family) + "_noise0" +
                                  std::to_string(static_cast<int>(tp.param.noise * 10));
                         });

}  // namespace
}  // namespace ovicut
