// landmarks.support and its refusal (algo/plan/landmarks.cpp): an accepted
// plan reports each landmark's support, and a landmark with fewer points
// than its minimum, or a foreleg tip whose band is not seen whole
// (band_support.hpp), is refused by name (LandmarkUnsupported), never
// planned.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plan_fixture.hpp"

namespace ovicut {
namespace {

struct Planned {
  config::CellConfig cfg = test::sim_config();
  sim::ScanSet set;
  cloud::VoxelGrid grid;
  std::size_t points_in = 0;
  Planned() : Planned(sim::CarcassModel::random(31), 31) {}
  Planned(const sim::CarcassModel& carcass, std::uint64_t seed, double noise_mm = -1, double hole_fraction = -1) {
    if (noise_mm >= 0) cfg.sim.scanner_noise_mm = noise_mm;
    if (hole_fraction >= 0) cfg.sim.hole_fraction = hole_fraction;
    EXPECT_TRUE(sim::simulate_scans(cfg, carcass, seed, set).has_value());
    const auto prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
    grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
    points_in = test::merge_set(cfg, set, grid);
  }
  // with_poses: the scanner poses given to the planner (the tip check tells
  // a hole from a part no pose sees, tip_visibility.hpp)
  Expected<plan::Plan, plan::PlanError> plan(const plan::PlanParams& prm, bool with_poses = false) {
    auto planner = std::make_unique<plan::Planner>(prm);
    planner->prepare(grid);
    const std::vector<Pose> scanners = test::scanner_poses(set, cfg.sim.true_X, cfg.sim.true_Y);
    if (with_poses) {
      EXPECT_TRUE(planner->set_scanners(scanners));
    }
    auto r = planner->plan(points_in);
    if (!r) return unexpected(r.error());
    return **r;
  }
};

plan::PlanParams params(const config::CellConfig& cfg) {
  auto prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  prm.check_reach = false;
  return prm;
}

TEST(LandmarkSupport, AcceptedPlanReportsEnoughSupport) {
  Planned p;
  const auto prm = params(p.cfg);
  auto r = p.plan(prm);
  ASSERT_TRUE(r.has_value()) << r.error().message.data();
  const auto& s = r->landmarks.support;
  EXPECT_GE(s[1].points, static_cast<std::size_t>(prm.min_neck_points));
  EXPECT_GE(s[2].points, static_cast<std::size_t>(prm.min_tip_points));
  EXPECT_GE(s[3].points, static_cast<std::size_t>(prm.min_tip_points));
  for (const auto& l : s) EXPECT_GE(l.spread_mm, 0.0);
}

TEST(LandmarkSupport, TooFewTipPointsRefusesNamingTheTip) {
  Planned p;
  auto prm = params(p.cfg);
  auto ok = p.plan(prm);
  ASSERT_TRUE(ok.has_value()) << ok.error().message.data();
  // One more point than the low-y tip has: that tip is now unsupported.
  prm.min_tip_points = static_cast<int>(ok->landmarks.support[2].points) + 1;
  auto r = p.plan(prm);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, plan::PlanErrorCode::LandmarkUnsupported);
  const std::string m = r.error().message.data();
  EXPECT_NE(m.find("foreleg tip on the"), std::string::npos) << m;
  EXPECT_NE(m.find("too few points"), std::string::npos) << m;
}

TEST(LandmarkSupport, TooFewNeckPointsRefusesNamingTheNeck) {
  Planned p;
  auto prm = params(p.cfg);
  auto ok = p.plan(prm);
  ASSERT_TRUE(ok.has_value()) << ok.error().message.data();
  prm.min_neck_points = static_cast<int>(ok->landmarks.support[1].points) + 1;
  auto r = p.plan(prm);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, plan::PlanErrorCode::LandmarkUnsupported);
  EXPECT_EQ(std::string(r.error().message.data()).rfind("z_neck not supported", 0), 0u) << r.error().message.data();
}

// Family 2, seed 5040 at 0.3 mm noise: a simulated scanner hole hides the
// lower half of the low-y tip's band (z_foreleg 2.1 mm off the truth when
// planned; docs/planning.md). Refused naming that tip and why: without the
// scan poses as a band not seen whole, with them as a hole (part of the
// missing half is what a pose sees). With the holes off the low-y tip
// passes the check (its shift is the hole's); the high-y tip's band is seen
// lopsided by the scan poses themselves (shift 2.5 mm with or without
// holes): refused without the poses, planned with them (what it lacks no
// pose sees).
TEST(LandmarkSupport, TipHiddenByAHoleRefusesNamingTheTip) {
  const auto carcass = sim::CarcassModel::random_family2(5040);
  Planned holed(carcass, 5040, 0.3);
  auto r = holed.plan(params(holed.cfg));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, plan::PlanErrorCode::LandmarkUnsupported);
  const std::string m = r.error().message.data();
  EXPECT_EQ(m.rfind("foreleg tip on the low-y side not supported: band centroid", 0), 0u) << m;
  EXPECT_NE(m.find("lower part is not seen"), std::string::npos) << m;
  auto rp = holed.plan(params(holed.cfg), true);
  ASSERT_FALSE(rp.has_value());
  const std::string mp = rp.error().message.data();
  EXPECT_EQ(mp.rfind("foreleg tip on the low-y side not supported: a hole in the scans", 0), 0u) << mp;
  Planned whole(carcass, 5040, 0.3, 0.0);
  auto w = whole.plan(params(whole.cfg));
  const std::string mw = w ? std::string() : std::string(w.error().message.data());
  EXPECT_EQ(mw.find("low-y"), std::string::npos) << mw;
  auto wp = whole.plan(params(whole.cfg), true);
  EXPECT_TRUE(wp.has_value()) << wp.error().message.data();
}

// Family 2 seed 5149 at 0.1 mm: the lower part of the low-y tip's end is
// seen by no scan pose, so its band leans (centroid 3.4 mm above the fitted
// end's centre), in the truth too (its z_foreleg is 0.12 mm off the truth:
// plan_accuracy_test, docs/planning.md). Refused without the scan poses;
// with them the missing part is found unseen and the carcass is planned.
TEST(LandmarkSupport, TipLopsidedWhereNoPoseSeesIsPlannedWithThePoses) {
  const auto carcass = sim::CarcassModel::random_family2(5149);
  Planned p(carcass, 5149, 0.1);
  auto r = p.plan(params(p.cfg));
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(std::string(r.error().message.data()).find("lower part is not seen"), std::string::npos)
      << r.error().message.data();
  auto rp = p.plan(params(p.cfg), true);
  ASSERT_TRUE(rp.has_value()) << rp.error().message.data();
  EXPECT_GT(rp->landmarks.tip_band[0].centroid_shift_z_mm, params(p.cfg).max_tip_centroid_shift_mm);
  EXPECT_EQ(rp->landmarks.tip_band[0].missing_seen_mm2, 0.0);
}

}  // namespace
}  // namespace ovicut
