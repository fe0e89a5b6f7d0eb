// The carcass model: envelope, landmarks by the spec's definitions, shape.
#include <gtest/gtest.h>

#include <cmath>

#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "tests/support/sanitizer_scale.hpp"

namespace {
using namespace ovicut;
using namespace ovicut::sim;

constexpr int kCarcasses = test::cases(200);

TEST(CarcassModel, RandomCarcassesStayInsideTheEnvelope) {
  const config::CuttingConfig cut;
  for (int s = 1; s <= kCarcasses; ++s) {
    const auto m = CarcassModel::random(static_cast<std::uint64_t>(s));
    const auto& t = m.truth();
    const auto& p = m.params();
    SCOPED_TRACE("seed " + std::to_string(s));
    const double H = t.z_hindleg - t.z_neck;
    EXPECT_GE(H, cut.height_min_mm);
    EXPECT_LE(H, cut.height_max_mm);
    EXPECT_GE(t.body_width_cut4, cut.width_min_mm);
    EXPECT_LE(t.body_width_cut4, cut.width_max_mm);
    EXPECT_LE(std::abs(p.yaw_deg), cut.facing_max_deg);
    EXPECT_GE(p.centre_x_mm, 1300);
    EXPECT_LE(p.centre_x_mm, 1500);
    EXPECT_LE(std::abs(p.centre_y_mm), 30);
    EXPECT_GE(t.z_neck, 350);
    EXPECT_LE(t.z_neck, 550);
    // landmarks in order, forelegs present on both sides, tips above the neck end
    EXPECT_LT(t.z_neck, t.z_foreleg);
    EXPECT_LT(t.z_foreleg, t.z_hindleg);
    EXPECT_LT(t.foreleg_tip[0].y(), t.centre.y());
    EXPECT_GT(t.foreleg_tip[1].y(), t.centre.y());
    for (std::size_t i = 0; i < 2; ++i) {
      const auto& f = p.forelegs[i];
      EXPECT_GT(t.foreleg_tip[i].z(), t.z_neck + f.end_radius_mm);  // the whole tip above the neck end
      EXPECT_GE(p.foreleg_below_horizontal_deg[i], 0.0);
      EXPECT_LE(p.foreleg_below_horizontal_deg[i], 45.0);
      const Vec3 axis = f.end - f.root;
      const double below = rad2deg(std::atan2(-axis.z(), std::hypot(axis.x(), axis.y())));
      EXPECT_NEAR(below, p.foreleg_below_horizontal_deg[i], 1e-9);
    }
    // the centre line within the placement (the visible centroid sits toward the back)
    EXPECT_NEAR(t.centre.y(), p.centre_y_mm, 40);
    EXPECT_NEAR(t.centre.x(), p.centre_x_mm + 60, 60);
    // cuts in order: 1 below 3 below ... 7
    const auto z = m.cut_heights(cut);
    for (std::size_t i = 0; i + 1 < z.size(); ++i) EXPECT_LT(z[i], z[i + 1]);
  }
}

TEST(CarcassModel, SameSeedSameCarcassOtherSeedOther) {
  const auto a = CarcassModel::random(42), b = CarcassModel::random(42), c = CarcassModel::random(43);
  EXPECT_EQ(a.params().height_mm, b.params().height_mm);
  EXPECT_EQ(a.truth().z_foreleg, b.truth().z_foreleg);
  EXPECT_EQ(a.truth().centre, b.truth().centre);
  EXPECT_NE(a.params().height_mm, c.params().height_mm);
  EXPECT_NE(a.truth().z_foreleg, c.truth().z_foreleg);
}

TEST(CarcassModel, CutHeightsFollowTheRatios) {
  const auto m = CarcassModel::random(7);
  config::CuttingConfig cut;
  cut.neck_ratio = 0.25;
  cut.ratios = {0.1, 0.2, 0.4, 0.8, 0.9};
  const auto z = m.cut_heights(cut);
  const auto& t = m.truth();
  EXPECT_DOUBLE_EQ(z[0], t.z_neck + 0.25 * (t.z_foreleg - t.z_neck));
  EXPECT_DOUBLE_EQ(z[2], t.z_foreleg + 0.2 * (t.z_hindleg - t.z_foreleg));
  EXPECT_DOUBLE_EQ(z[5], t.z_foreleg + 0.9 * (t.z_hindleg - t.z_foreleg));
}

// The landmarks are extremes of the true surface, checked on a grid of
// points around the carcass.
TEST(CarcassModel, LandmarksAreTheSurfaceExtremes) {
  for (int s = 1; s <= 40; ++s) {
    const auto m = CarcassModel::random(static_cast<std::uint64_t>(s));
    const auto& t = m.truth();
    SCOPED_TRACE("seed " + std::to_string(s));
    // nothing below the neck end, its face just above it
    const Vec3 c0 = m.frame().t;
    EXPECT_TRUE(m.contains(c0 + Vec3(0, 0, 0.3)));
    EXPECT_NEAR(m.distance_to_surface(c0), 0.0, 1e-6);
    for (double x = -200; x <= 200; x += 4)
      for (double y = -200; y <= 200; y += 4) EXPECT_FALSE(m.contains(Vec3(c0.x() + x, c0.y() + y, t.z_neck - 0.3)));
    // nothing above the hind legs' ends; the higher leg's cut face just below
    int inside_below = 0;
    for (double x = -100; x <= 100; x += 2)
      for (double y = -300; y <= 300; y += 2) {
        const Vec3 q(c0.x() + x, c0.y() + y, t.z_hindleg);
        EXPECT_FALSE(m.contains(q + Vec3(0, 0, 0.3)));
        if (m.contains(q - Vec3(0, 0, 0.3))) ++inside_below;
      }
    EXPECT_GT(inside_below, 0);
    // foreleg tips on the surface and the farthest of their side, horizontally
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_LT(m.distance_to_surface(t.foreleg_tip[i]), 0.01);
      const Vec3 h = Vec3(t.foreleg_tip[i].x() - t.centre.x(), t.foreleg_tip[i].y() - t.centre.y(), 0).normalized();
      EXPECT_GT(m.signed_distance(t.foreleg_tip[i] + 0.3 * h), 0.0);
      EXPECT_LT(m.signed_distance(t.foreleg_tip[i] - 0.3 * h), 0.0);
    }
  }
}

// Cut 7's slab crosses two separate parts (the hind legs): the centre of the
// carcass at that height is outside, the legs on both sides inside.
TEST(CarcassModel, Cut7CrossesTwoHindLegs) {
  const config::CuttingConfig cut;
  for (int s = 1; s <= kCarcasses; ++s) {
    const auto m = CarcassModel::random(static_cast<std::uint64_t>(s));
    SCOPED_TRACE("seed " + std::to_string(s));
    const double z7 = m.cut_heights(cut)[5];
    int inside_low = 0, inside_high = 0;
    for (double x = -200; x <= 200; x += 2) {
      for (double y = -400; y <= 400; y += 2) {
        const Vec3 local(x, y, z7 - m.truth().z_neck);
        const Vec3 p = m.frame().apply(local);
        const bool in = m.contains(p);
        if (std::abs(y) < 8) {
          EXPECT_FALSE(in) << "legs joined at y " << y;
        }
        if (in) {
          (y < 0 ? inside_low : inside_high)++;
        }
      }
    }
    EXPECT_GT(inside_low, 100);
    EXPECT_GT(inside_high, 100);
  }
}

TEST(CarcassModel, BodyWidthAtCut4IsTheSectionsExtent) {
  for (int s = 1; s <= test::cases(20); ++s) {
    const auto m = CarcassModel::random(static_cast<std::uint64_t>(s));
    const auto& t = m.truth();
    const double z4 = t.z_foreleg + 0.5 * (t.z_hindleg - t.z_foreleg);
    double lo = 1e30, hi = -1e30;
    for (double x = m.frame().t.x() - 300; x <= m.frame().t.x() + 300; x += 1)
      for (double y = -350; y <= 350; y += 0.5)
        if (m.contains(Vec3(x, y, z4))) {
          lo = std::min(lo, y);
          hi = std::max(hi, y);
        }
    EXPECT_NEAR(hi - lo, t.body_width_cut4, 1.5) << "seed " << s;
  }
}

TEST(CarcassModel, RayHitsAreOnTheSurfaceFacingTheRay) {
  const auto m = CarcassModel::nominal();
  int hits = 0;
  for (double z = 300; z <= 1800; z += 25)
    for (double y = -500; y <= 500; y += 25) {
      const Vec3 o(2100, y * 0.5, z + 100);
      const Vec3 d = (Vec3(1400, y, z) - o).normalized();
      double t = 0;
      Vec3 n;
      if (!m.intersect(o, d, t, n)) continue;
      ++hits;
      EXPECT_LT(m.distance_to_surface(o + t * d), 0.02);
      EXPECT_LT(n.dot(d), 1e-9);
      EXPECT_NEAR(n.norm(), 1.0, 1e-9);
      EXPECT_GT(m.signed_distance(o + 0.99 * t * d), 0.0);
    }
  EXPECT_GT(hits, 500);
}

TEST(CarcassModel, NominalIsMidEnvelope) {
  const auto m = CarcassModel::nominal();
  EXPECT_DOUBLE_EQ(m.params().centre_x_mm, 1400);
  EXPECT_DOUBLE_EQ(m.params().yaw_deg, 0);
  EXPECT_DOUBLE_EQ(m.truth().z_neck, 450);
  EXPECT_DOUBLE_EQ(m.truth().z_hindleg - m.truth().z_neck, 1150);
  // The centre line is integrated numerically over the visible half of the
  // surface (720 steps a section): symmetric to within 0.01 mm, not exactly.
  EXPECT_NEAR(m.truth().centre.y(), 0, 0.01);
}

}  // namespace
