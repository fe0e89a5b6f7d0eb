// The solid primitives: distances against brute force, rays against distances.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/carcass/carcass_shape.hpp"
#include "sim/carcass/sim_random.hpp"

namespace {
using namespace ovicut;
using namespace ovicut::sim;

// Distance to the convex hull of two spheres = distance to the union of the
// interpolated spheres (outside it): brute force over the segment.
double brute_round_cone(const Vec3& p, const Vec3& a, double ra, const Vec3& b, double rb) {
  double best = 1e30;
  for (int i = 0; i <= 20000; ++i) {
    const double s = i / 20000.0;
    best = std::min(best, (p - (a + s * (b - a))).norm() - (ra + s * (rb - ra)));
  }
  return best;
}

TEST(RoundCone, DistanceMatchesBruteForceOutside) {
  const Vec3 a(0, 0, 0), b(40, 250, -120);
  const shape::RoundCone rc(a, 45, b, 22);
  Rng rng(3);
  int checked = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(rng.uniform(-150, 200), rng.uniform(-150, 400), rng.uniform(-250, 150));
    const double bf = brute_round_cone(p, a, 45, b, 22);
    if (bf < 0.5) continue;
    EXPECT_NEAR(rc.signed_distance(p), bf, 0.02) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

TEST(RoundCone, RayHitsLieOnTheSurfaceAndCutFaceIsFlat) {
  const shape::RoundCone rc(Vec3(0, 0, 0), 60, Vec3(0, 100, 300), 25, 310.0);
  Rng rng(5);
  int hits = 0, top = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 o(rng.uniform(400, 600), rng.uniform(-200, 300), rng.uniform(-100, 600));
    const Vec3 target(0, rng.uniform(-40, 140), rng.uniform(-50, 330));
    const Vec3 d = (target - o).normalized();
    double t = 0;
    Vec3 n;
    if (!rc.intersect(o, d, 0, 1e9, t, n)) continue;
    ++hits;
    const Vec3 p = o + t * d;
    EXPECT_NEAR(rc.signed_distance(p), 0.0, 2e-4);
    EXPECT_LE(p.z(), 310.0 + 1e-3);
    EXPECT_LT(n.dot(d), 0.0);  // entering: the normal faces the ray
    if (p.z() > 309.99) {
      ++top;
      EXPECT_NEAR(n.z(), 1.0, 1e-3);
    }
    // Nothing of the solid before the hit along the ray.
    for (double s = 0.05; s < 1.0; s += 0.05) EXPECT_GT(rc.signed_distance(o + s * t * d), 0.0);
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(top, 0);
}

shape::Loft test_loft() {
  return shape::Loft({0, 100, 300, 600, 800},
                     {{50, 55, 45}, {55, 60, 50}, {150, 80, 55}, {170, 90, 60}, {140, 75, 55}});
}

TEST(Loft, SignedDistanceMatchesSampledSurface) {
  const shape::Loft L = test_loft();
  // Brute force: the lateral surface sampled densely, plus the flat ends.
  std::vector<Vec3> surf;
  for (double z = 0; z <= 800; z += 1.0) {
    const auto s = L.section(z);
    for (int k = 0; k < 720; ++k) {
      const double th = 2 * kPi * k / 720, c = std::cos(th);
      surf.emplace_back((c >= 0 ? s.back_mm : s.belly_mm) * c, s.half_width_mm * std::sin(th), z);
    }
  }
  Rng rng(11);
  for (int i = 0; i < 60; ++i) {
    const double z = rng.uniform(20, 780), th = rng.uniform(0, 2 * kPi), c = std::cos(th);
    const auto s = L.section(z);
    const double off = rng.uniform(-10, 30);
    const double a = c >= 0 ? s.back_mm : s.belly_mm;
    const Vec3 p((a + off) * c, (s.half_width_mm + off) * std::sin(th), z);
    double bf = 1e30;
    for (const auto& q : surf) bf = std::min(bf, (p - q).norm());
    const double sd = L.signed_distance(p);
    // the brute force's samples are up to ~0.8 mm apart: it can only be longer
    EXPECT_LE(std::abs(sd), bf + 0.02) << p.transpose();
    EXPECT_GE(std::abs(sd), bf - 0.8) << p.transpose();
    const bool inside = ((p.x() / a) * (p.x() / a) + (p.y() / s.half_width_mm) * (p.y() / s.half_width_mm)) < 1;
    EXPECT_EQ(sd < 0, inside);
  }
}

TEST(Loft, RayHitsLieOnTheSurface) {
  const shape::Loft L = test_loft();
  Rng rng(13);
  int hits = 0, bottom = 0;
  for (int i = 0; i < 3000; ++i) {
    const double phi = rng.uniform(-1.2, 1.2);
    const Vec3 o(700 * std::cos(phi), 700 * std::sin(phi), rng.uniform(-300, 1000));
    const Vec3 target(rng.uniform(-50, 50), rng.uniform(-150, 150), rng.uniform(-50, 850));
    const Vec3 d = (target - o).normalized();
    double t = 0;
    Vec3 n;
    if (!L.intersect(o, d, 0, 1e9, t, n)) {
      // A miss: the ray passes outside the solid everywhere (coarse check).
      for (double s = 0; s < 1500; s += 2) EXPECT_GT(L.bound(o + s * d), -0.5);
      continue;
    }
    ++hits;
    const Vec3 p = o + t * d;
    EXPECT_NEAR(L.signed_distance(p), 0.0, 0.01) << p.transpose();
    EXPECT_LT(n.dot(d), 1e-9);
    if (p.z() < 1e-3) {
      ++bottom;
      EXPECT_NEAR(n.z(), -1.0, 1e-9);
    }
    for (double s = 0.02; s < 1.0; s += 0.02) EXPECT_GT(L.bound(o + s * t * d), 0.0);
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(bottom, 0);
}

}  // namespace
