// The error budget of a plan through a solved calibration: the carcass's
// scans are rendered at the true cell; the planner maps them into {O2} with
// X and Y. Each carcass is planned twice from the same scans, once with the
// true X, Y and once with X, Y solved by the shipped robust method from
// simulated calibration samples at the configured pose noise (the generator
// and solver `ovicut sim --calibrate` uses, through calib.json's text), and
// both plans are measured against the spec's truth (accuracy.hpp). The
// difference between the two plans is the calibration's share of the error.
// CI runs one carcass per family at the configured noise; the full run with
// the calibration noise scaled 1x, 2x, 3x, 10x (docs/planning.md, "Error budget"):
//   OVICUT_BUDGET_SEEDS=10 build/default/tests/plan/plan_calib_budget_test
// OVICUT_BUDGET_X_ERROR_DEG=0.5 turns the solved X by that angle (about the
// flange's x axis) before planning: a deliberately worse calibration, to
// show that the checks fire.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "accuracy.hpp"
#include "algo/calib/robust.hpp"
#include "algo/calib/so3.hpp"
#include "app/calibration/calib_json.hpp"
#include "sim/calib/calib_samples.hpp"

namespace ovicut {
namespace {

constexpr int kCiSeeds = 1;

// The goal: landmarks and cut planes within 1 mm, waypoints within 1.5 mm
// of the true surface. It holds on the CI carcasses; not on every carcass
// of the full run (docs/planning.md, "Error budget").
constexpr double kGoalMm = 1.0, kPathGoalMm = 1.5;
// The calibration's share, |solved-calibration plan - true-calibration plan|,
// per landmark and cut plane at the configured calibration noise: measured
// up to 0.45 mm on the CI carcasses, bounded with margin. Not the goal: over
// 20 carcasses the share reaches 3.9 mm (docs/planning.md, "Error budget").
constexpr double kShareMm = 0.6;

int env_int(const char* name, int fallback) {
  const char* e = std::getenv(name);
  return e ? std::max(1, std::atoi(e)) : fallback;
}

double env_double(const char* name, double fallback) {
  const char* e = std::getenv(name);
  return e ? std::atof(e) : fallback;
}

// How good the solved calibration is: its errors against the true cell,
// what the solver reports (calib.json's residual_rms), and what the error
// does to the scans, the largest displacement of a scan point in {O2}
// between the true and the solved map Y^-1 A_i X (and its z part).
struct CalibQuality {
  double x_rot_deg = 0, x_mm = 0, y_rot_deg = 0, y_mm = 0;
  double rms_rot_deg = 0, rms_mm = 0;
  double std_x_rot_deg = 0, std_x_mm = 0, std_y_rot_deg = 0, std_y_mm = 0;  // calib.json's std, norms of the 3
  double map_max_mm = 0, map_dz_max_mm = 0;
};

struct BudgetSample {
  int family = 1;
  std::uint64_t seed = 0;
  double calib_scale = 1;
  std::string failed;  // truth, scans or calibration could not be made
  CalibQuality calib;
  test::AccuracySample with_true, with_solved;
  std::array<double, 10> share{};  // |solved - true|: z_neck, z_foreleg, z_hindleg, centre (xy), planes 1, 3..7
};

// calib.json of a calibration of the configured cell: samples with the
// configured pose noise times `scale`, solved by the robust method (as
// `ovicut sim --calibrate`), written and read back as text.
Expected<app::CalibFile, std::string> solved_calibration(const config::CellConfig& cfg, std::uint64_t seed,
                                                         double scale) {
  sim::CalibSimOptions co;
  co.samples = static_cast<std::size_t>(cfg.sim.calibration_samples);
  co.noise_rot_deg = scale * cfg.calibration.noise_rot_deg;
  co.noise_mm = scale * cfg.calibration.noise_mm;
  co.seed = seed;
  co.scan_robot = cfg.scan_robot.opw;
  co.cut_robot = cfg.cut_robot.opw;
  co.scan_limits = cfg.scan_robot.limits;
  co.cut_limits = cfg.cut_robot.limits;
  const calib::Estimate truth{cfg.sim.true_X, cfg.sim.true_Y, cfg.sim.true_Z};
  auto set = std::make_unique<sim::CalibSimSet>();
  if (!sim::generate_calib_samples(truth, co, *set)) return unexpected(std::string("calibration samples"));
  calib::RobustOptions ro;
  ro.noise.rot_rad = deg2rad(std::max(co.noise_rot_deg, 1e-4));
  ro.noise.trans_mm = std::max(co.noise_mm, 1e-3);
  auto out = calib::solve_robust(set->measured.span(), ro);
  if (!out) return unexpected("calibration: " + std::string(out.error().message()));
  app::CalibFile f = app::calib_file_from_result(*out);
  f.date = "2026-12-23T00:00:00Z";
  f.samples_total = static_cast<int>(set->measured.size());
  auto back = app::parse_calib_json(app::calib_json_text(f), "calib.json");
  if (!back) return unexpected("calib.json: " + back.error().what);
  return *back;
}

CalibQuality quality_of(const config::CellConfig& cfg, const app::CalibFile& c, const sim::ScanSet& set) {
  CalibQuality q;
  q.x_rot_deg = rad2deg(calib::rotation_angle_between(c.X.R, cfg.sim.true_X.R));
  q.x_mm = (c.X.t - cfg.sim.true_X.t).norm();
  q.y_rot_deg = rad2deg(calib::rotation_angle_between(c.Y.R, cfg.sim.true_Y.R));
  q.y_mm = (c.Y.t - cfg.sim.true_Y.t).norm();
  q.rms_rot_deg = c.rms_rot_deg;
  q.rms_mm = c.rms_mm;
  q.std_x_rot_deg = c.std_X.rot_deg.norm();
  q.std_x_mm = c.std_X.trans_mm.norm();
  q.std_y_rot_deg = c.std_Y.rot_deg.norm();
  q.std_y_mm = c.std_Y.trans_mm.norm();
  for (std::size_t i = 0; i < set.clouds.size(); ++i) {
    const Pose truth = cfg.sim.true_Y.inverse() * set.flange[i] * cfg.sim.true_X;
    const Pose solved = c.Y.inverse() * set.flange[i] * c.X;
    for (const cloud::Point& p : set.clouds[i].points()) {
      const Vec3 d = solved.apply(p.cast<double>()) - truth.apply(p.cast<double>());
      q.map_max_mm = std::max(q.map_max_mm, d.norm());
      q.map_dz_max_mm = std::max(q.map_dz_max_mm, std::abs(d.z()));
    }
  }
  return q;
}

// One carcass at the configured scanner noise, planned with the true and
// with a solved calibration at each of `scales` (one sample per scale).
std::vector<BudgetSample> measure_budget(int family, std::uint64_t seed, const std::vector<double>& scales) {
  const config::CellConfig& cfg = test::sim_config();
  const sim::CarcassModel carcass = test::carcass_of(family, seed);
  std::vector<BudgetSample> out(scales.size());
  for (std::size_t k = 0; k < scales.size(); ++k) {
    out[k].family = family;
    out[k].seed = seed;
    out[k].calib_scale = scales[k];
  }
  auto fail = [&](const std::string& why) {
    for (auto& b : out) b.failed = why;
    return out;
  };
  auto truth = sim::visible_truth(cfg, carcass);
  if (!truth) return fail("truth: " + truth.error());
  sim::ScanSet set;
  if (auto r = sim::simulate_scans(cfg, carcass, seed, set); !r) return fail("scans: " + r.error());
  test::PlanFigures f_true;
  const test::AccuracySample with_true =
      test::plan_and_measure(cfg, carcass, *truth, set, cfg.sim.true_X, cfg.sim.true_Y, &f_true);
  const double x_error_deg = env_double("OVICUT_BUDGET_X_ERROR_DEG", 0.0);
  for (BudgetSample& b : out) {
    b.with_true = with_true;
    auto c = solved_calibration(cfg, seed + 17, b.calib_scale);
    if (!c) {
      b.failed = c.error();
      continue;
    }
    c->X.R = c->X.R * calib::so3_exp(Vec3(deg2rad(x_error_deg), 0, 0));
    b.calib = quality_of(cfg, *c, set);
    if (std::getenv("OVICUT_ACCURACY_VERBOSE"))
      std::printf(
          "family %d seed %llu calibration %gx: X %.4f deg %.3f mm, Y %.4f deg %.3f mm, scan points moved %.2f mm\n",
          family, static_cast<unsigned long long>(seed), b.calib_scale, b.calib.x_rot_deg, b.calib.x_mm,
          b.calib.y_rot_deg, b.calib.y_mm, b.calib.map_max_mm);
    test::PlanFigures f;
    b.with_solved = test::plan_and_measure(cfg, carcass, *truth, set, c->X, c->Y, &f);
    if (b.with_true.refused || b.with_solved.refused) continue;
    b.share = {std::abs(f.z_neck - f_true.z_neck), std::abs(f.z_foreleg - f_true.z_foreleg),
               std::abs(f.z_hindleg - f_true.z_hindleg), (f.centre - f_true.centre).norm()};
    for (std::size_t i = 0; i < 6; ++i) b.share[4 + i] = std::abs(f.plane_z[i] - f_true.plane_z[i]);
  }
  return out;
}

std::uint64_t seed_of(int family, int i) { return static_cast<std::uint64_t>(7000 + 100 * family + 37 * i); }

// The goal on one plan: the three heights and the six planes within
// 1 mm; the waypoints within 1.5 mm of the true surface.
bool planes_within_goal(const test::AccuracySample& s) {
  for (std::size_t k = 0; k < 3; ++k)
    if (s.landmark[k] > kGoalMm) return false;
  for (double e : s.plane)
    if (e > kGoalMm) return false;
  return true;
}
bool paths_within_goal(const test::AccuracySample& s) {
  for (double e : s.surf)
    if (e > kPathGoalMm) return false;
  return true;
}

// The table of docs/planning.md: per landmark and cut, the error with the
// true and with the solved calibration and the calibration's share
// (median and max over the carcasses planned both ways).
void print_budget(const char* title, const std::vector<BudgetSample>& v) {
  static const char* kNames[] = {"z_neck",  "z_foreleg", "z_hindleg", "centre (xy)", "plane 1", "plane 3",
                                 "plane 4", "plane 5",   "plane 6",   "plane 7",     "path 1",  "path 2",
                                 "path 3",  "path 4",    "path 5",    "path 6",      "path 7"};
  std::vector<std::vector<double>> et(17), es(17), sh(10);
  std::vector<double> xr, xt, yr, yt, rr, rt, sxr, sxt, syr, syt, mm, mz;
  int refused = 0, failed = 0, planes_true = 0, planes_solved = 0, paths_true = 0, paths_solved = 0;
  for (const auto& b : v) {
    if (!b.failed.empty()) {
      ++failed;
      continue;
    }
    xr.push_back(b.calib.x_rot_deg);
    xt.push_back(b.calib.x_mm);
    yr.push_back(b.calib.y_rot_deg);
    yt.push_back(b.calib.y_mm);
    rr.push_back(b.calib.rms_rot_deg);
    rt.push_back(b.calib.rms_mm);
    sxr.push_back(b.calib.std_x_rot_deg);
    sxt.push_back(b.calib.std_x_mm);
    syr.push_back(b.calib.std_y_rot_deg);
    syt.push_back(b.calib.std_y_mm);
    mm.push_back(b.calib.map_max_mm);
    mz.push_back(b.calib.map_dz_max_mm);
    if (b.with_true.refused || b.with_solved.refused) {
      ++refused;
      continue;
    }
    planes_true += planes_within_goal(b.with_true);
    planes_solved += planes_within_goal(b.with_solved);
    paths_true += paths_within_goal(b.with_true);
    paths_solved += paths_within_goal(b.with_solved);
    for (std::size_t i = 0; i < 17; ++i) {
      et[i].push_back(i < 4 ? b.with_true.landmark[i] : i < 10 ? b.with_true.plane[i - 4] : b.with_true.surf[i - 10]);
      es[i].push_back(i < 4    ? b.with_solved.landmark[i]
                      : i < 10 ? b.with_solved.plane[i - 4]
                               : b.with_solved.surf[i - 10]);
      if (i < 10) sh[i].push_back(b.share[i]);
    }
  }
  auto q = [](const std::vector<double>& c) { return test::quantiles(c); };
  std::printf("%s: %zu carcasses, %d refused, %d not made\n", title, v.size(), refused, failed);
  std::printf(
      "calibration (median / max): X %.4f / %.4f deg, %.3f / %.3f mm; Y %.4f / %.4f deg, %.3f / %.3f mm; "
      "residual_rms %.4f / %.4f deg, %.3f / %.3f mm; std X %.4f / %.4f deg, %.3f / %.3f mm; std Y %.4f / %.4f deg, "
      "%.3f / %.3f mm; scan points moved %.2f / %.2f mm (z %.2f / %.2f mm)\n",
      q(xr).median, q(xr).max, q(xt).median, q(xt).max, q(yr).median, q(yr).max, q(yt).median, q(yt).max, q(rr).median,
      q(rr).max, q(rt).median, q(rt).max, q(sxr).median, q(sxr).max, q(sxt).median, q(sxt).max, q(syr).median,
      q(syr).max, q(syt).median, q(syt).max, q(mm).median, q(mm).max, q(mz).median, q(mz).max);
  std::printf(
      "within the goal, true / solved calibration: heights and planes <= 1 mm %d / %d, waypoints <= 1.5 mm %d / "
      "%d\n",
      planes_true, planes_solved, paths_true, paths_solved);
  std::printf(
      "| error (mm) | true calib median | true max | solved calib median | solved max | share median | share max |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n");
  for (std::size_t i = 0; i < 17; ++i) {
    if (i < 10)
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", kNames[i], q(et[i]).median, q(et[i]).max,
                  q(es[i]).median, q(es[i]).max, q(sh[i]).median, q(sh[i]).max);
    else
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f | - | - |\n", kNames[i], q(et[i]).median, q(et[i]).max,
                  q(es[i]).median, q(es[i]).max);
  }
}

class PlanCalibBudget : public ::testing::TestWithParam<int> {};

TEST_P(PlanCalibBudget, SolvedCalibrationKeepsThePlanWithin1mm) {
  const int family = GetParam();
  const int n = env_int("OVICUT_BUDGET_SEEDS", kCiSeeds);
  std::vector<BudgetSample> all;
  for (int i = 0; i < n; ++i) {
    const BudgetSample b = measure_budget(family, seed_of(family, i), {1.0})[0];
    all.push_back(b);
    SCOPED_TRACE("family " + std::to_string(family) + " seed " + std::to_string(b.seed));
    ASSERT_TRUE(b.failed.empty()) << b.failed;
    ASSERT_FALSE(b.with_true.refused) << b.with_true.reason;
    ASSERT_FALSE(b.with_solved.refused) << b.with_solved.reason;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_LE(b.with_solved.landmark[k], kGoalMm) << "landmark " << k << " with the solved calibration";
      EXPECT_LE(b.share[k], kShareMm) << "landmark " << k << ": the calibration's share";
    }
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_LE(b.with_solved.plane[k], kGoalMm) << "plane " << k << " with the solved calibration";
      EXPECT_LE(b.share[4 + k], kShareMm) << "plane " << k << ": the calibration's share";
    }
  }
  print_budget(("family " + std::to_string(family) + ", calibration noise 1x").c_str(), all);
}

INSTANTIATE_TEST_SUITE_P(Families, PlanCalibBudget, ::testing::Values(1, 2),
                         [](const auto& tp) { return "family" + std::to_string(tp.param); });

// Outside CI (OVICUT_BUDGET_SEEDS set): how the plan error grows with the
// calibration noise, the configured pose noise times 1, 2, 3 and 10. Nothing
// asserted but that every carcass was planned: the numbers go to the docs.
// Registered only when asked for, so that ctest never lists it as skipped.
class CalibNoiseSweep : public ::testing::Test {
 public:
  void TestBody() override {
    const int n = env_int("OVICUT_BUDGET_SEEDS", kCiSeeds);
    const std::vector<double> scales{1.0, 2.0, 3.0, 10.0};
    std::vector<std::vector<BudgetSample>> by_scale(scales.size());
    for (int family = 1; family <= 2; ++family)
      for (int i = 0; i < n; ++i) {
        const auto v = measure_budget(family, seed_of(family, i), scales);
        for (std::size_t k = 0; k < scales.size(); ++k) {
          EXPECT_TRUE(v[k].failed.empty()) << v[k].failed;
          by_scale[k].push_back(v[k]);
        }
      }
    for (std::size_t k = 0; k < scales.size(); ++k)
      print_budget(("both families, calibration noise " + std::to_string(static_cast<int>(scales[k])) + "x").c_str(),
                   by_scale[k]);
  }
};

[[maybe_unused]] const bool kSweepRegistered = [] {
  if (std::getenv("OVICUT_BUDGET_SEEDS") != nullptr)
    ::testing::RegisterTest("PlanCalibBudgetSweep", "ErrorGrowsWithTheCalibrationNoise", nullptr, nullptr, __FILE__,
                            __LINE__, []() -> ::testing::Test* { return new CalibNoiseSweep; });
  return true;
}();

}  // namespace
}  // namespace ovicut
