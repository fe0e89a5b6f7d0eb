// Over many random simulated carcasses: landmarks, cut planes, waypoints
// against the carcass model's truth (spec cutting-scheme.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "algo/kinematics/opw.hpp"
#include "algo/plan/landmarks.hpp"
#include "plan_fixture.hpp"

namespace ovicut {
namespace {

// 50 carcasses in 5 batches (one ctest entry each, to keep each under a
// minute); under the sanitizers, which run the same code 3-5x slower, 10.
#ifdef OVICUT_SANITIZED
constexpr int kBatches = 5, kPerBatch = 2;
#else
constexpr int kBatches = 5, kPerBatch = 10;
#endif

struct Stats {
  double lm = 0, plane = 0, surf = 0;
};

void check_plan(const config::CellConfig& cfg, const sim::CarcassModel& carcass, const plan::Planner& planner,
                const plan::Plan& p, Stats& st) {
  const auto& t = carcass.truth();
  const auto& L = p.landmarks;
  if (std::getenv("OVICUT_PLAN_VERBOSE"))
    std::printf("dz_neck %+.2f dz_foreleg %+.2f dz_hindleg %+.2f tips %+.2f %+.2f centre %+.1f %+.1f\n",
                L.z_neck - t.z_neck, L.z_foreleg - t.z_foreleg, L.z_hindleg - t.z_hindleg,
                L.foreleg_tip[0].z() - t.foreleg_tip[0].z(), L.foreleg_tip[1].z() - t.foreleg_tip[1].z(),
                L.centre.x() - t.centre.x(), L.centre.y() - t.centre.y());
  EXPECT_NEAR(L.z_neck, t.z_neck, 2.0);
  // z_foreleg: each tip from the sphere fitted round the farthest sample
  // (landmarks.cpp), so the sparse grazing band the scans see of the limb's
  // end does not pull it (the raw farthest sample was up to 3.3 mm off).
  EXPECT_NEAR(L.z_foreleg, t.z_foreleg, 2.0);
  EXPECT_NEAR(L.z_hindleg, t.z_hindleg, 2.0);
  // centre line: the truth integrates the body surface with normals up to
  // 120 deg from +x, more than the scans see; the cloud's lies ~10 mm toward the back.
  EXPECT_NEAR(L.centre.x(), t.centre.x(), 20.0);
  EXPECT_NEAR(L.centre.y(), t.centre.y(), 8.0);
  // Each tip against the model's analytic tip, which assumes the whole end
  // cap is seen; the spec defines the tip on the visible surface, and
  // plan_accuracy_test checks it there (to 1 mm). Here: 4 mm.
  for (int s = 0; s < 2; ++s) {
    EXPECT_NEAR(L.foreleg_tip[static_cast<std::size_t>(s)].z(), t.foreleg_tip[static_cast<std::size_t>(s)].z(), 4.0)
        << "tip " << s;
  }
  st.lm = std::max(
      {st.lm, std::abs(L.z_neck - t.z_neck), std::abs(L.z_foreleg - t.z_foreleg), std::abs(L.z_hindleg - t.z_hindleg)});
  const auto zt = carcass.cut_heights(cfg.cutting);
  const std::array<int, 6> ids{1, 3, 4, 5, 6, 7};
  const double s = cfg.cutting.waypoint_spacing_mm;
  for (std::size_t k = 0; k < 6; ++k) {
    const plan::Cut& c = p.cuts[static_cast<std::size_t>(ids[k] - 1)];
    EXPECT_NEAR(c.plane_point.z(), zt[k], 2.0) << "cut " << ids[k];
    st.plane = std::max(st.plane, std::abs(c.plane_point.z() - zt[k]));
    ASSERT_GE(c.waypoints.size(), 5u) << "cut " << c.id;
    // low-y end to high-y end, parts in turn, spaced as configured
    EXPECT_LT(c.waypoints.front().p.y(), c.waypoints.back().p.y()) << "cut " << c.id;
    for (std::size_t i = 1; i < c.waypoints.size(); ++i) {
      const double d = (c.waypoints[i].p - c.waypoints[i - 1].p).norm();
      const bool last_of_part = i + 1 == c.waypoints.size() || c.waypoints[i + 1].part != c.waypoints[i].part;
      if (c.waypoints[i].part != c.waypoints[i - 1].part) {
        EXPECT_GT(d, cfg.cutting.part_gap_mm * 0.9) << "cut " << c.id << " gap between parts";
        EXPECT_LT(c.waypoints[i - 1].part, c.waypoints[i].part);
      } else if (last_of_part) {
        EXPECT_LE(d, s + 1e-6) << "cut " << c.id << " last step " << i;
        EXPECT_GT(d, 0.0);
      } else {
        EXPECT_LE(d, s + 1e-6) << "cut " << c.id << " step " << i;  // arc length s, chord <= s
        EXPECT_GT(d, 0.9 * s) << "cut " << c.id << " step " << i;
      }
    }
    // covering the visible width: the path's y-range spans the slab's
    float ylo = 1e30f, yhi = -1e30f;
    for (const auto& q : planner.filtered())
      if (std::abs(q.z() - zt[k]) <= cfg.cutting.slab_mm) ylo = std::min(ylo, q.y()), yhi = std::max(yhi, q.y());
    double wlo = 1e30, whi = -1e30;
    for (const auto& w : c.waypoints) wlo = std::min(wlo, w.p.y()), whi = std::max(whi, w.p.y());
    EXPECT_LT(wlo, ylo + 6.0) << "cut " << c.id;
    EXPECT_GT(whi, yhi - 6.0) << "cut " << c.id;
  }
  // cut 2 joins c (cut 5's first waypoint) to a (cut 1's first waypoint)
  const plan::Cut& c2 = p.cuts[1];
  ASSERT_GE(c2.waypoints.size(), 2u);
  EXPECT_LT((c2.waypoints.front().p - p.cuts[4].waypoints.front().p).norm(), 1e-9);
  EXPECT_LT((c2.waypoints.back().p - p.cuts[0].waypoints.front().p).norm(), 1e-9);
  EXPECT_NEAR(c2.plane_normal.norm(), 1.0, 1e-9);
  // every waypoint on the true surface; the blade in the cut plane, z_U inward
  for (const plan::Cut& c : p.cuts) {
    for (const auto& w : c.waypoints) {
      const double d = carcass.distance_to_surface(w.p);
      EXPECT_LT(d, 2.0) << "cut " << c.id;
      st.surf = std::max(st.surf, d);
      const Mat3 R = w.q.toRotationMatrix();
      EXPECT_LT(std::abs(R.col(1).cross(c.plane_normal).norm()), c.id == 2 ? 0.2 : 1e-6) << "cut " << c.id;
      EXPECT_LT(R.col(2).dot(w.outward), 0.0) << "cut " << c.id;
    }
  }
}

class PlanSim : public ::testing::TestWithParam<int> {};

// Geometry only: reachability depends on the cutter's tool frame and is
// tested in plan_reach_test.cpp.
TEST_P(PlanSim, RandomCarcassesMatchTheTruth) {
  const config::CellConfig& cfg = test::sim_config();
  plan::PlanParams prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  prm.check_reach = false;
  auto planner = std::make_unique<plan::Planner>(prm);
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  sim::ScanSet set;
  Stats st;
  int refused = 0;
  for (int i = 0; i < kPerBatch; ++i) {
    const auto seed = static_cast<std::uint64_t>(1000 + GetParam() * kPerBatch + i);
    const sim::CarcassModel carcass = sim::CarcassModel::random(seed);
    auto r = sim::simulate_scans(cfg, carcass, seed, set);
    ASSERT_TRUE(r.has_value()) << r.error();
    const std::size_t in = test::merge_set(cfg, set, grid);
    planner->prepare(grid);
    const std::vector<Pose> scanners = test::scanner_poses(set, cfg.sim.true_X, cfg.sim.true_Y);
    planner->set_scanners(scanners);  // as the plan worker: the tip check knows what each pose sees
    auto res = planner->plan(in);
    if (!res) {
      ++refused;
      // A tip hidden by a hole in the scans is refused by design (the
      // checks of band_support.hpp and tip_visibility.hpp): not an error,
      // as in plan_accuracy_test. Any other refusal is.
      const std::string m = res.error().message.data();
      std::printf("refused: carcass %llu: %s\n", static_cast<unsigned long long>(seed), m.c_str());
      if (m.find("foreleg tip on the") != 0 || m.find("a hole in the scans") == std::string::npos)
        ADD_FAILURE() << "carcass " << seed << ": " << m;
      continue;
    }
    SCOPED_TRACE("carcass seed " + std::to_string(seed));
    check_plan(cfg, carcass, *planner, **res, st);
  }
  std::printf("max errors: landmarks %.2f mm, cut planes %.2f mm, waypoints to surface %.2f mm; refused %d\n", st.lm,
              st.plane, st.surf, refused);
  // measured 2 of 50 (docs/planning.md); more than 2 in a batch is a regression
  EXPECT_LE(refused, std::max(1, kPerBatch / 5)) << "refused in this batch";
}

// Refusals, on the nominal carcass: each names what is wrong; reachability
// refused names the cut and the waypoint.
TEST(PlanSimRefusals, EachSaysWhich) {
  const config::CellConfig& cfg = test::sim_config();
  const plan::PlanParams base = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  cloud::VoxelGrid grid;
  grid.reserve(base.max_voxels, static_cast<float>(base.voxel_mm));
  sim::ScanSet set;
  const sim::CarcassModel carcass = sim::CarcassModel::nominal();
  ASSERT_TRUE(sim::simulate_scans(cfg, carcass, 7, set).has_value());
  const std::size_t in = test::merge_set(cfg, set, grid);
  auto run = [&](const plan::PlanParams& prm) {
    auto planner = std::make_unique<plan::Planner>(prm);
    planner->prepare(grid);
    auto r = planner->plan(in);
    EXPECT_FALSE(r.has_value());
    return r ? plan::PlanError{} : r.error();
  };
  plan::PlanParams p = base;
  p.check_reach = false;
  {
    auto q = p;
    q.height_max_mm = 700;
    const auto e = run(q);
    EXPECT_EQ(e.code, plan::PlanErrorCode::HeightOutOfRange);
    EXPECT_NE(std::string(e.message.data()).find("height out of range"), std::string::npos);
  }
  {
    auto q = p;
    q.width_max_mm = 100;
    EXPECT_EQ(run(q).code, plan::PlanErrorCode::WidthOutOfRange);
  }
  {
    auto q = p;
    q.facing_max_deg = 0.001;
    EXPECT_EQ(run(q).code, plan::PlanErrorCode::FacingOutOfRange);
  }
  {
    auto q = p;
    q.min_slab_points = 1000000;
    const auto e = run(q);
    EXPECT_EQ(e.code, plan::PlanErrorCode::SlabTooFewPoints);
    EXPECT_EQ(e.cut, 1);
  }
  {
    auto q = p;
    q.foreleg_min_reach_mm = 1000;  // no limb reaches that far: both "missing"
    const auto e = run(q);
    EXPECT_EQ(e.code, plan::PlanErrorCode::MissingForeleg);
    EXPECT_NE(std::string(e.message.data()).find("missing foreleg on the low-y side"), std::string::npos);
  }
  {
    // a foreleg really cut off: crop the lower half beyond the body's half-width on the high-y side
    cloud::VoxelGrid g2;
    g2.reserve(base.max_voxels, static_cast<float>(base.voxel_mm));
    cloud::CropSet crop;
    const auto& t = carcass.truth();
    crop.add(cloud::Box{cloud::Point(0, static_cast<float>(t.centre.y() + 0.5 * t.body_width_cut4 - 5), 0),
                        cloud::Point(5000, 5000, static_cast<float>(t.z_neck + 500))});
    cloud::MergeCounts counts;
    for (std::size_t i = 0; i < set.clouds.size(); ++i)
      cloud::merge_carcass_scan(cfg.sim.true_Y, set.flange[i], cfg.sim.true_X, crop, set.clouds[i].points(), g2,
                                counts);
    auto planner = std::make_unique<plan::Planner>(p);
    planner->prepare(g2);
    auto r = planner->plan(counts.in);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, plan::PlanErrorCode::MissingForeleg);
    EXPECT_NE(std::string(r.error().message.data()).find("high-y side"), std::string::npos);
  }
  {
    // a cutter 1.5 m long folds the arm past its joint limits on the back
    auto q = base;
    q.tool.t = Vec3(0, 0, 1500);
    const auto e = run(q);
    EXPECT_EQ(e.code, plan::PlanErrorCode::Unreachable);
    EXPECT_GE(e.cut, 1);
    EXPECT_LE(e.cut, 7);
    const std::string m = e.message.data();
    EXPECT_NE(m.find("cut " + std::to_string(e.cut) + ":"), std::string::npos) << m;
    EXPECT_TRUE(m.find("waypoint " + std::to_string(e.waypoint) + " unreachable") != std::string::npos ||
                m.find("approach unreachable") != std::string::npos ||
                m.find("retract unreachable") != std::string::npos)
        << m;
  }
}

INSTANTIATE_TEST_SUITE_P(Batches, PlanSim, ::testing::Range(0, kBatches));

}  // namespace
}  // namespace ovicut
