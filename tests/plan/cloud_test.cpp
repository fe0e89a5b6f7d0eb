// algo/cloud (voxel grid, outlier filter, merge) and algo/plan's contour
// tracer on synthetic shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algo/cloud/density_filter.hpp"
#include "algo/cloud/merge.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "tests/plan/contour_fixture.hpp"
#include "algo/plan/resample.hpp"

namespace ovicut {
namespace {

using cloud::Point;

TEST(VoxelGrid, OneCentroidPerVoxelAndMergeAddsUp) {
  cloud::VoxelGrid g, h;
  g.reserve(100, 2.f);
  h.reserve(100, 2.f);
  EXPECT_TRUE(g.insert(Point(0.5f, 0.5f, 0.5f)));
  EXPECT_TRUE(g.insert(Point(1.5f, 1.5f, 1.5f)));   // same voxel
  EXPECT_TRUE(g.insert(Point(-0.5f, 0.5f, 0.5f)));  // x < 0: another
  EXPECT_TRUE(h.insert(Point(1.0f, 1.0f, 1.0f)));
  EXPECT_TRUE(g.merge(h));
  EXPECT_EQ(g.size(), 2u);
  cloud::PointCloud c(10);
  g.centroids(c);
  EXPECT_NEAR(c[0].x(), 1.0f, 1e-6f);
  EXPECT_NEAR(c[1].x(), -0.5f, 1e-6f);
  // full: a new voxel is refused, an old one still accepted
  cloud::VoxelGrid f;
  f.reserve(1, 2.f);
  EXPECT_TRUE(f.insert(Point(0, 0, 0)));
  EXPECT_FALSE(f.insert(Point(10, 0, 0)));
  EXPECT_TRUE(f.insert(Point(0.1f, 0, 0)));
  f.clear();
  EXPECT_EQ(f.size(), 0u);
  EXPECT_TRUE(f.insert(Point(10, 0, 0)));
}

// A plane sampled every 2 mm with strays floating in front of it and a small speck.
TEST(DensityFilter, RemovesStraysAndSpecksKeepsTheSurface) {
  std::vector<Point> pts;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) pts.emplace_back(1000.f, 2.f * static_cast<float>(i), 2.f * static_cast<float>(j));
  const std::size_t surface = pts.size();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 200.f), front(15.f, 200.f);
  for (int k = 0; k < 300; ++k) pts.emplace_back(1000.f + front(rng), u(rng), u(rng));
  for (int k = 0; k < 4; ++k) pts.emplace_back(1100.f + static_cast<float>(k), 50.f, 50.f);  // a speck of 4
  cloud::DensityFilter f;
  f.reserve(pts.size(), 4.f);
  cloud::PointCloud out(pts.size());
  f.filter(pts, 16, out);
  std::size_t kept_surface = 0, kept_strays = 0;
  for (const auto& p : out.points()) (std::abs(p.x() - 1000.f) < 1e-3f ? kept_surface : kept_strays)++;
  EXPECT_EQ(kept_strays, 0u);
  EXPECT_EQ(kept_surface, surface);  // corners of the plane included
}

// Scans of a known object (an elliptic cylinder) from several poses land on
// it after the merge transform, within the noise.
TEST(Merge, ScansOfAKnownObjectLandOnIt) {
  const double a = 150, b = 100;  // semi-axes x, y; axis at (1400, 0)
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.2);
  cloud::PointCloud merged(100000);
  cloud::MergeCounts counts;
  const Pose Y{Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix(), Vec3(2700, 0, 0)};  // {O1}->{O2}
  const Pose X{Eigen::AngleAxisd(0.01, Vec3::UnitX()).toRotationMatrix(), Vec3(1, -2, 120)};
  for (int s = 0; s < 5; ++s) {
    const Pose A{Eigen::AngleAxisd(0.2 * (s - 2), Vec3::UnitZ()).toRotationMatrix() *
                     Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix(),
                 Vec3(500, 100.0 * (s - 2), 800)};
    const Pose S = Y.inverse() * A * X;  // {O2}->{S}
    std::vector<Point> scan;
    for (int i = 0; i < 60; ++i)
      for (int k = 0; k < 40; ++k) {
        const double th = -1.2 + 2.4 * i / 59.0;
        Vec3 q(1400 + a * std::cos(th), b * std::sin(th), 700 + 5.0 * k);
        q.x() += noise(rng);
        scan.push_back(S.inverse().apply(q).cast<float>());  // the scanner's view of it
      }
    cloud::merge_scan(cloud::to_float(cloud::scan_to_base(Y, A, X)), cloud::CropSet{}, scan, merged, counts);
  }
  ASSERT_EQ(merged.size(), 5u * 60 * 40);
  double worst = 0;
  for (const auto& p : merged.points()) {
    const double u = (p.x() - 1400) / a, v = p.y() / b;
    worst = std::max(worst, std::abs(std::sqrt(u * u + v * v) - 1.0) * a);
  }
  EXPECT_LT(worst, 1.2);  // 0.2 mm noise, 6 sigma
}

TEST(Resample, ArcLengthWithBothEnds) {
  std::vector<Eigen::Vector2d> poly{{0, 0}, {25, 0}, {25, 7}};
  std::vector<Eigen::Vector2d> out;
  out.reserve(10);
  ASSERT_TRUE(plan::resample_polyline<Eigen::Vector2d>(poly, 10, out));
  ASSERT_EQ(out.size(), 5u);  // 0, 10, 20, 30 (at 25,5), end (25,7)
  EXPECT_NEAR((out[3] - Eigen::Vector2d(25, 5)).norm(), 0, 1e-9);
  EXPECT_EQ(out.back(), Eigen::Vector2d(25, 7));
}

std::vector<Point> arc(double cx, double cy, double r, double th0, double th1, double z, double step = 1.0) {
  std::vector<Point> pts;
  const int n = static_cast<int>(std::abs(th1 - th0) * r / step);
  for (int i = 0; i <= n; ++i)
    for (int dz = -1; dz <= 1; ++dz) {
      const double th = th0 + (th1 - th0) * i / n;
      pts.emplace_back(static_cast<float>(cx + r * std::cos(th)), static_cast<float>(cy + r * std::sin(th)),
                       static_cast<float>(z + dz));
    }
  return pts;
}

// A C-shaped contour whose ends curl back (y not monotonic): followed along
// the curve from the low-y end to the high-y end, spaced by arc length.
TEST(Contour, FollowsACurlingFlankFromLowYToHighY) {
  const auto pts = arc(1400, 0, 150, -2.2, 2.2, 1000);  // beyond +-90 deg: curls toward -x
  const auto [out, parts] = test::trace_slab(pts, 1000);
  EXPECT_EQ(parts, 1);
  ASSERT_GT(out.size(), 60u);
  EXPECT_LT(out.front().p.y(), out.back().p.y());
  // monotonic in angle: along the contour, not sorted by y
  double prev = -10;
  for (const auto& c : out) {
    const double th = std::atan2(c.p.y(), c.p.x() - 1400);
    EXPECT_GT(th, prev);
    prev = th;
    EXPECT_NEAR(std::hypot(c.p.x() - 1400, c.p.y()), 150, 1.0);
    // inward points to the axis
    EXPECT_GT(c.inward.dot(Eigen::Vector2d(1400 - c.p.x(), -c.p.y()).normalized()), 0.95);
  }
  EXPECT_NEAR(std::atan2(out.front().p.y(), out.front().p.x() - 1400), -2.2, 0.05);
  EXPECT_NEAR(std::atan2(out.back().p.y(), out.back().p.x() - 1400), 2.2, 0.05);
}

// Two separate parts (hind legs): each covered in turn, the low-y part first.
TEST(Contour, CoversSeparatePartsLowYFirst) {
  auto pts = arc(1400, 120, 50, -1.8, 1.8, 1500);
  const auto left = arc(1400, -120, 50, -1.8, 1.8, 1500);
  pts.insert(pts.end(), left.begin(), left.end());
  const auto [out, parts] = test::trace_slab(pts, 1500);
  EXPECT_EQ(parts, 2);
  std::size_t switch_at = 0;
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].part != out[i - 1].part) switch_at = i;
  ASSERT_GT(switch_at, 0u);
  for (std::size_t i = 0; i < switch_at; ++i) EXPECT_LT(out[i].p.y(), 0) << i;
  for (std::size_t i = switch_at; i < out.size(); ++i) EXPECT_GT(out[i].p.y(), 0) << i;
}

// A short part of the slab (a 12 mm patch 40 mm off the flank, apart by more
// than part_gap_mm) is surface the plane crosses: kept as its own part, not
// dropped (the cut is never shortened silently).
TEST(Contour, KeepsAShortSeparatePart) {
  auto pts = arc(1400, 0, 150, -1.0, 1.0, 1000);
  for (int i = 0; i <= 12; ++i)
    for (int dz = -1; dz <= 1; ++dz)
      pts.emplace_back(1590.0f, static_cast<float>(i - 6), static_cast<float>(1000 + dz));
  const auto [out, parts] = test::trace_slab(pts, 1000);
  EXPECT_EQ(parts, 2);
  int on_patch = 0;
  for (const auto& c : out)
    if (c.p.x() > 1585) {
      ++on_patch;
      EXPECT_NEAR(c.p.y(), 0.0, 7.0);
    }
  EXPECT_GE(on_patch, 2);
}

// A patch of a single cell apart from the rest is kept too, as a part of one
// waypoint on it (not dropped).
TEST(Contour, KeepsASingleCellPartAsOneWaypoint) {
  auto pts = arc(1400, 0, 150, -1.0, 1.0, 1000);
  for (int dz = -1; dz <= 1; ++dz) pts.emplace_back(1590.5f, 0.5f, static_cast<float>(1000 + dz));
  const auto [out, parts] = test::trace_slab(pts, 1000);
  EXPECT_EQ(parts, 2);
  int on_patch = 0;
  for (const auto& c : out)
    if (c.p.x() > 1585) {
      ++on_patch;
      EXPECT_NEAR(c.p.x(), 1590.5, 0.1);
      EXPECT_NEAR(c.p.y(), 0.5, 0.1);
      EXPECT_NEAR(c.inward.norm(), 1.0, 1e-9);
    }
  EXPECT_EQ(on_patch, 1);
}

}  // namespace
}  // namespace ovicut
