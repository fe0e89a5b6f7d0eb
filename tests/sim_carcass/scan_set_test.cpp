// The 25 scans of a carcass: merged into {O2} they lie on the carcass, cover
// its back and both flanks from the neck end to the hind legs, and a perfect
// planner on them finds the model's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <unordered_set>

#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_pose_design.hpp"
#include "sim/scanner/scan_set.hpp"
#include "sim/scanner/visible_truth.hpp"
#include "tests/support/sanitizer_scale.hpp"

namespace {
using namespace ovicut;
using namespace ovicut::sim;

// Occupied 3 mm cells of a merged cloud, for coverage queries.
struct Occupancy {
  std::unordered_set<std::uint64_t> cells;
  static std::uint64_t key(long x, long y, long z) {
    return (static_cast<std::uint64_t>(x + (1 << 20)) << 42) | (static_cast<std::uint64_t>(y + (1 << 20)) << 21) |
           static_cast<std::uint64_t>(z + (1 << 20));
  }
  void add(const Vec3& p) { cells.insert(key(std::lround(p.x() / 3), std::lround(p.y() / 3), std::lround(p.z() / 3))); }
  bool near(const Vec3& p) const {  // a point within ~3-6 mm
    const long x = std::lround(p.x() / 3), y = std::lround(p.y() / 3), z = std::lround(p.z() / 3);
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long c = -1; c <= 1; ++c)
          if (cells.count(key(x + a, y + b, z + c))) return true;
    return false;
  }
};

TEST(ScanSet, MergedScansLieOnTheCarcassAndCoverBackAndFlanks) {
  const auto cfg = sim_test_config();
  ScanSet set;
  for (int s = 1; s <= test::cases(8); ++s) {
    SCOPED_TRACE("seed " + std::to_string(s));
    const auto m = CarcassModel::random(static_cast<std::uint64_t>(s));
    ASSERT_TRUE(simulate_scans(cfg, m, static_cast<std::uint64_t>(s), set));
    ASSERT_EQ(set.clouds.size(), 25u);
    Occupancy occ;
    std::size_t total = 0, on = 0;
    for (std::size_t i = 0; i < 25; ++i) {
      if (i >= 10) {
        EXPECT_GT(set.clouds[i].size(), 1000u) << set.names[i];
      }  // areas 1-2 may be above a short carcass
      EXPECT_LE(set.clouds[i].size(), static_cast<std::size_t>(cfg.capacity.max_points_per_scan));
      const Pose T = scanner_in_O2(cfg.sim, set.flange[i]);
      for (std::size_t k = 0; k < set.clouds[i].size(); ++k) {
        const Vec3 p = T.apply(set.clouds[i][k].cast<double>());
        occ.add(p);
        if (k % 17 == 0) {
          ++total;
          if (m.distance_to_surface(p) < 1.0) ++on;
        }
      }
    }
    EXPECT_GT(static_cast<double>(on) / static_cast<double>(total), 0.99);
    // Coverage: points of the body's surface, back and flanks (outward normal
    // within 100 deg of +x of {O2}, i.e. past the widest point of a flank),
    // from the neck end to the crotch.
    const auto& p = m.params();
    const double H = p.height_mm, top = p.body.back().z_frac * H;
    int want = 0, seen = 0;
    for (double z = 3; z < top - 3; z += 15) {
      for (int k = 0; k < 72; ++k) {
        const double th = 2 * kPi * k / 72.0;
        // section by the model: find the surface along the ray from the axis
        const Vec3 dir_l(std::cos(th), std::sin(th), 0);
        const Vec3 dir = m.frame().R * dir_l;
        if (dir.x() < std::cos(deg2rad(130))) continue;
        const Vec3 c = m.frame().apply(Vec3(0, 0, z));
        double lo = 0, hi = 400;
        for (int it = 0; it < 40; ++it) {
          const double mid = 0.5 * (lo + hi);
          (m.contains(c + mid * dir) ? lo : hi) = mid;
        }
        const Vec3 q = c + lo * dir;
        // skip spots hidden under a limb (inside another part, or a limb in front)
        if (m.distance_to_surface(q) > 0.5) continue;
        Vec3 n;
        for (int a = 0; a < 3; ++a) {
          Vec3 e = Vec3::Zero();
          e[a] = 0.05;
          n[a] = m.signed_distance(q + e) - m.signed_distance(q - e);
        }
        if (n.normalized().x() < std::cos(deg2rad(100))) continue;
        ++want;
        if (occ.near(q)) ++seen;
      }
    }
    EXPECT_GT(want, 1000);
    EXPECT_GT(static_cast<double>(seen) / want, 0.97) << seen << " of " << want;
    // the landmarks' points are seen
    const auto& t = m.truth();
    EXPECT_TRUE(occ.near(t.foreleg_tip[0]));
    EXPECT_TRUE(occ.near(t.foreleg_tip[1]));
    for (const auto& leg : p.hind_legs) {
      const Vec3 e = m.frame().apply(Vec3(leg.end.x(), leg.end.y(), leg.z_cut_mm));
      bool rim = false;
      for (int k = 0; k < 36 && !rim; ++k) {
        const double th = 2 * kPi * k / 36;
        rim = occ.near(e + 0.8 * leg.end_radius_mm * Vec3(std::cos(th), std::sin(th), 0));
      }
      EXPECT_TRUE(rim) << "hind leg end";
    }
  }
}

// The model's truth is what the spec's definitions give on the visible,
// noise-free surface of the configured scans.
TEST(ScanSet, TruthMatchesTheVisibleSurface) {
  const auto cfg = sim_test_config();
  for (int s = 1; s <= test::cases(4); ++s) {
    SCOPED_TRACE("seed " + std::to_string(s));
    const auto m = CarcassModel::random(static_cast<std::uint64_t>(s));
    auto v = visible_truth(cfg, m);
    ASSERT_TRUE(v) << v.error();
    const auto& a = m.truth();
    const auto& b = v->truth;
    EXPECT_NEAR(b.z_neck, a.z_neck, 1.0);
    EXPECT_NEAR(b.z_hindleg, a.z_hindleg, 1.0);
    EXPECT_NEAR(b.z_foreleg, a.z_foreleg, 1.0);
    // The model's analytic tip is the far point of the end sphere; the
    // spec's tip (the visible truth) is the centroid of the visible surface
    // within 5 mm of it, 2.5 mm inside on a fully seen cap and more where
    // the scans see the cap from one side.
    for (std::size_t i = 0; i < 2; ++i) EXPECT_LT((b.foreleg_tip[i] - a.foreleg_tip[i]).norm(), 8.0);
    EXPECT_NEAR(b.centre.x(), a.centre.x(), 15.0);
    EXPECT_NEAR(b.centre.y(), a.centre.y(), 5.0);
    EXPECT_NEAR(b.body_width_cut4, a.body_width_cut4, 4.0);
  }
}

// Each patch counts once however many scans see it: a second scan from the
// same pose adds points, not area, so the area-weighted landmarks (centre
// line, tips) do not move. Weighting each point by its footprint alone
// would pull them toward what that pose sees.
TEST(ScanSet, TruthCountsEachPatchOnceHoweverManyScansSeeIt) {
  auto cfg = sim_test_config();
  const auto m = CarcassModel::random(5);
  auto once = visible_truth(cfg, m, 2.0);
  ASSERT_TRUE(once) << once.error();
  // poses that see the middle third and a foreleg tip, each taken twice
  // (counted by footprint alone, they move the centre 0.24 mm, a tip 1.4 mm)
  cfg.scan.poses.push_back(cfg.scan.poses[12]);
  cfg.scan.poses.push_back(cfg.scan.poses[20]);
  auto twice = visible_truth(cfg, m, 2.0);
  ASSERT_TRUE(twice) << twice.error();
  EXPECT_GT(twice->points, once->points);
  EXPECT_LT((twice->truth.centre - once->truth.centre).head<2>().norm(), 0.02);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_LT((twice->truth.foreleg_tip[i] - once->truth.foreleg_tip[i]).norm(), 0.02) << i;
}

TEST(ScanSet, DeterministicAndReusesItsMemory) {
  const auto cfg = sim_test_config();
  const auto m = CarcassModel::random(3);
  ScanSet a, b;
  ASSERT_TRUE(simulate_scans(cfg, m, 99, a));
  ASSERT_TRUE(simulate_scans(cfg, m, 99, b));
  for (std::size_t i = 0; i < a.clouds.size(); ++i) {
    ASSERT_EQ(a.clouds[i].size(), b.clouds[i].size());
    for (std::size_t k = 0; k < a.clouds[i].size(); ++k) ASSERT_EQ(a.clouds[i][k], b.clouds[i][k]);
    EXPECT_EQ(a.flange[i].t, b.flange[i].t);
    EXPECT_EQ(a.names[i], b.names[i]);
  }
  EXPECT_EQ(a.names[0], "area1_scan1");
  EXPECT_EQ(a.names[24], "area5_scan5");
  std::vector<const void*> data;
  for (const auto& c : a.clouds) data.push_back(c.points().data());
  ASSERT_TRUE(simulate_scans(cfg, CarcassModel::random(4), 5, a));
  for (std::size_t i = 0; i < a.clouds.size(); ++i) EXPECT_EQ(a.clouds[i].points().data(), data[i]) << "reallocated";
}

TEST(ScanSet, ReportedFlangeIsWhereTheArmStands) {
  const auto cfg = sim_test_config();
  const auto m = CarcassModel::nominal();
  ScanSet set;
  ASSERT_TRUE(simulate_scans(cfg, m, 1, set));
  for (std::size_t i = 0; i < 25; ++i) EXPECT_LT((set.flange[i].t - cfg.scan.poses[i].flange.t).norm(), 1e-12);
  ASSERT_TRUE(simulate_scans(cfg, m, 1, set, StandError{0.5, 0.05}));
  double moved = 0;
  for (std::size_t i = 0; i < 25; ++i) {
    const double d = (set.flange[i].t - cfg.scan.poses[i].flange.t).norm();
    EXPECT_LE(d, 0.5 * std::sqrt(3.0) + 1e-9);
    moved += d;
    // the cloud, merged with the reported pose, still lies on the carcass
    const Pose T = scanner_in_O2(cfg.sim, set.flange[i]);
    std::size_t on = 0, n = 0;
    for (std::size_t k = 0; k < set.clouds[i].size(); k += 50, ++n)
      on += m.distance_to_surface(T.apply(set.clouds[i][k].cast<double>())) < 1.0;
    if (n > 0) {
      EXPECT_GT(static_cast<double>(on) / static_cast<double>(n), 0.97);
    }
  }
  EXPECT_GT(moved, 0.0);
}

TEST(ScanSet, RefusesMorePosesThanCapacity) {
  auto cfg = sim_test_config();
  cfg.capacity.max_scans = 10;
  ScanSet set;
  auto r = simulate_scans(cfg, CarcassModel::nominal(), 1, set);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("max_scans"), std::string::npos);
  cfg.scan.poses.clear();
  EXPECT_FALSE(simulate_scans(cfg, CarcassModel::nominal(), 1, set));
}

}  // namespace
