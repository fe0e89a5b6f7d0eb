// The real AXB = YCZ data sets of ../shared/data/calib (no ground truth):
// cross-validation, fit on the even samples and predict AXB against YCZ on
// the odd ones. Skipped, saying so, where the data are absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "algo/calib/paper.hpp"
#include "algo/calib/residual_model.hpp"
#include "algo/calib/robust.hpp"
#include "app/calibration/sample_file.hpp"

namespace ovicut::calib {
namespace {

struct Held {
  double rms_deg, rms_mm, med_deg, med_mm;
};

Held held_out(const SampleSet& all, const Estimate& e) {
  std::vector<double> r, t;
  double sr = 0, st = 0;
  for (std::size_t i = 1; i < all.size(); i += 2) {
    const Vec6 x = sample_residual(all[i], e);
    r.push_back(rad2deg(x.head<3>().norm()));
    t.push_back(x.tail<3>().norm());
    sr += r.back() * r.back();
    st += t.back() * t.back();
  }
  std::sort(r.begin(), r.end());
  std::sort(t.begin(), t.end());
  const double m = static_cast<double>(r.size());
  return {std::sqrt(sr / m), std::sqrt(st / m), r[r.size() / 2], t[t.size() / 2]};
}

void run_set(const char* file, double noise_deg, double noise_mm, double max_med_deg, double max_med_mm) {
  const std::string path = std::string(OVICUT_SHARED_DIR) + "/data/calib/" + file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent: real-data check not run";
  auto all = std::make_unique<SampleSet>();
  auto rd = app::read_sample_file(path, 10, kMaxSamples, "test", *all);
  ASSERT_TRUE(rd) << rd.error();
  auto even = std::make_unique<SampleSet>();
  for (std::size_t i = 0; i < all->size(); i += 2) even->push_back((*all)[i]);
  RobustOptions ro;
  ro.noise = {deg2rad(noise_deg), noise_mm};
  auto r = solve_robust(even->span(), ro);
  ASSERT_TRUE(r) << r.error().message();
  PaperOptions po;
  po.init = PaperInit::ClosedForm;
  auto p = solve_paper(even->span(), po);
  ASSERT_TRUE(p) << p.error().message();
  const Held hr = held_out(*all, r->est), hp = held_out(*all, p->est);
  std::printf(
      "%s: fit on %zu, %zu outliers; held-out robust rms %.2f deg %.2f mm (median %.2f / %.2f); "
      "paper rms %.2f deg %.2f mm (median %.2f / %.2f)\n",
      file, even->size(), r->outliers.size(), hr.rms_deg, hr.rms_mm, hr.med_deg, hr.med_mm, hp.rms_deg, hp.rms_mm,
      hp.med_deg, hp.med_mm);
  EXPECT_LT(hr.med_deg, max_med_deg);
  EXPECT_LT(hr.med_mm, max_med_mm);
  // On real data with an assumed noise model robust is on a par with paper
  // (docs/bench-calib.md has the figures; on NAO paper predicts translations
  // a few per cent better): no worse than 10 % in held-out rms.
  EXPECT_LE(hr.rms_mm, hp.rms_mm * 1.10);
  EXPECT_LE(hr.rms_deg, hp.rms_deg * 1.10);
}

TEST(CalibRealData, NaoCrossValidation) { run_set("nao_ma2018.csv", 0.5, 0.7, 1.0, 1.5); }
TEST(CalibRealData, AbbIrb120CrossValidation) { run_set("abb_irb120_dual_tf2.csv", 2.0, 7.0, 4.0, 14.0); }

}  // namespace
}  // namespace ovicut::calib
