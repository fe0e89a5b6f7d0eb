// The scanner model: points on the surface within the noise, in range, in
// the field of view, only surfaces facing the scanner; strays, holes,
// capacity, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_pose_design.hpp"
#include "sim/scanner/scan_set.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace {
using namespace ovicut;
using namespace ovicut::sim;

struct Fixture {
  config::CellConfig cfg = sim_test_config();
  CarcassModel carcass = CarcassModel::random(5);
  cloud::PointCloud out{300000};
  Pose pose(std::size_t i) const { return scanner_in_O2(cfg.sim, cfg.scan.poses[i].flange); }
};

TEST(ScannerModel, PointsLieOnTheSurfaceWithinTheNoiseExceptStrays) {
  Fixture f;
  const ScannerModel sc(f.cfg.scanner, f.cfg.sim);
  std::size_t total = 0, strays = 0;
  for (std::size_t i : {2u, 7u, 12u, 17u, 22u, 0u, 24u}) {
    auto r = sc.render(f.carcass, f.pose(i), 9, f.out);
    ASSERT_TRUE(r) << r.error();
    EXPECT_EQ(*r, f.out.size());
    if (i > 4) {
      EXPECT_GT(f.out.size(), 5000u) << "scan " << i;
    }  // the top area may be above a short carcass
    const Pose T = f.pose(i);
    for (const auto& p : f.out.points()) {
      const Vec3 q = T.apply(p.cast<double>());
      const double s = f.carcass.signed_distance(q);
      if (std::abs(s) > 1.2) {  // 6 sigma
        ++strays;
        EXPECT_GT(s, 3.0) << "a stray floats in front of the surface";
      }
      const double range = p.cast<double>().norm();
      EXPECT_GE(range, f.cfg.scanner.range_min_mm - 1.0);
      EXPECT_LE(range, f.cfg.scanner.range_max_mm + 1.0);
      EXPECT_LE(std::abs(std::atan2(p.x(), p.z())), deg2rad(f.cfg.scanner.fov_h_deg / 2) + 1e-3);
      EXPECT_LE(std::abs(std::atan2(p.y(), p.z())), deg2rad(f.cfg.scanner.fov_v_deg / 2) + 1e-3);
    }
    total += f.out.size();
  }
  const double frac = static_cast<double>(strays) / static_cast<double>(total);
  EXPECT_GT(frac, 0.3 * f.cfg.sim.stray_fraction);
  EXPECT_LT(frac, 2.0 * f.cfg.sim.stray_fraction);
}

TEST(ScannerModel, NoiseFreePointsAreFirstHitsFacingTheScanner) {
  Fixture f;
  f.cfg.sim.scanner_noise_mm = 0;
  f.cfg.sim.stray_fraction = 0;
  f.cfg.sim.hole_fraction = 0;
  const ScannerModel sc(f.cfg.scanner, f.cfg.sim);
  const Pose T = f.pose(10);
  ASSERT_TRUE(sc.render(f.carcass, T, 1, f.out));
  ASSERT_GT(f.out.size(), 1000u);
  const double cmax = std::cos(deg2rad(f.cfg.sim.scanner_max_incidence_deg));
  for (std::size_t k = 0; k < f.out.size(); k += 13) {
    const Vec3 p = T.apply(f.out[k].cast<double>());
    EXPECT_LT(f.carcass.distance_to_surface(p), 0.02);
    const Vec3 d = (p - T.t).normalized();
    double t = 0;
    Vec3 n;
    ASSERT_TRUE(f.carcass.intersect(T.t, d, t, n));
    EXPECT_NEAR(t, (p - T.t).norm(), 0.01);  // nothing in front of it
    EXPECT_GE(-d.dot(n), cmax - 1e-3);       // facing the scanner
  }
}

TEST(ScannerModel, HolesDropPatchesOfAboutTheConfiguredFraction) {
  Fixture f;
  f.cfg.sim.stray_fraction = 0;
  f.cfg.sim.hole_fraction = 0;
  const Pose T = f.pose(12);
  ASSERT_TRUE(ScannerModel(f.cfg.scanner, f.cfg.sim).render(f.carcass, T, 3, f.out));
  const double full = static_cast<double>(f.out.size());
  f.cfg.sim.hole_fraction = 0.1;
  ASSERT_TRUE(ScannerModel(f.cfg.scanner, f.cfg.sim).render(f.carcass, T, 3, f.out));
  const double holed = static_cast<double>(f.out.size());
  EXPECT_NEAR(1.0 - holed / full, 0.1, 0.05);
}

TEST(ScannerModel, StopsAtCapacityAndSaysSo) {
  Fixture f;
  cloud::PointCloud small(1000);
  auto r = ScannerModel(f.cfg.scanner, f.cfg.sim).render(f.carcass, f.pose(12), 1, small);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("capacity of 1000"), std::string::npos) << r.error();
  EXPECT_EQ(small.size(), 1000u);
  EXPECT_EQ(small.capacity(), 1000u);
}

TEST(ScannerModel, SameSeedSameCloudOtherSeedOtherNoise) {
  Fixture f;
  const ScannerModel sc(f.cfg.scanner, f.cfg.sim);
  cloud::PointCloud a(300000), b(300000), c(300000);
  ASSERT_TRUE(sc.render(f.carcass, f.pose(6), 11, a));
  ASSERT_TRUE(sc.render(f.carcass, f.pose(6), 11, b));
  ASSERT_TRUE(sc.render(f.carcass, f.pose(6), 12, c));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]);
  bool differ = a.size() != c.size();
  for (std::size_t i = 0; !differ && i < a.size(); ++i) differ = !(a[i] == c[i]);
  EXPECT_TRUE(differ);
}

TEST(ScannerModel, GridFollowsFovAndSpacing) {
  const config::ScannerConfig s;
  config::SimConfig sim;
  sim.point_spacing_mm = 2.0;
  const ScannerModel m(s, sim);
  EXPECT_EQ(m.columns(), static_cast<int>(std::lround(deg2rad(60.0) / (2.0 / 640.0))));
  EXPECT_EQ(m.rows(), static_cast<int>(std::lround(deg2rad(45.0) / (2.0 / 640.0))));
  // neighbouring rays ~2 mm apart at the working distance
  EXPECT_NEAR((m.ray(100, 100) - m.ray(101, 100)).norm() * 640.0, 2.0, 0.2);
}

}  // namespace
