// cloud::PointBuckets (cut 2's nearest-surface index) against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "algo/cloud/point_buckets.hpp"

namespace ovicut {
namespace {

using cloud::Point;

struct Hit {
  float d2;
  std::uint32_t i;
};

// The k nearest by sorting every distance (same float formula, ties by index).
std::vector<Hit> brute_knn(const std::vector<Point>& pts, const Point& q, std::size_t k) {
  std::vector<Hit> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float dx = q.x() - pts[i].x(), dy = q.y() - pts[i].y(), dz = q.z() - pts[i].z();
    all.push_back(Hit{dx * dx + dy * dy + dz * dz, static_cast<std::uint32_t>(i)});
  }
  std::sort(all.begin(), all.end(),
            [](const Hit& a, const Hit& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.i < b.i); });
  all.resize(std::min(k, all.size()));
  return all;
}

// A curved sheet of points (like a band of carcass surface) with some strays.
std::vector<Point> sheet(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<float> u(-100.f, 100.f), s(0.f, 1.f);
  std::vector<Point> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = u(rng), y = u(rng);
    const float z = s(rng) < 0.02f ? u(rng) : 0.004f * (x * x - y * y) + 0.2f * s(rng);
    pts.emplace_back(x, y, z);
  }
  return pts;
}

TEST(PointBuckets, KnnMatchesBruteForceNearAndFarFromThePoints) {
  std::mt19937 rng(7);
  const std::vector<Point> pts = sheet(rng, 3000);
  std::uniform_real_distribution<float> far(-300.f, 300.f);
  for (const float cell : {2.f, 8.f, 40.f}) {
    cloud::PointBuckets b;
    b.reserve(pts.size(), 1u << 16);
    ASSERT_TRUE(b.build(pts, cell));
    for (int t = 0; t < 200; ++t) {
      // half the queries on the sheet, half anywhere (also outside the box)
      const Point q = t % 2 == 0 ? Point(pts[static_cast<std::size_t>(t) * 13 % pts.size()] + Point(0.3f, -0.2f, 0.5f))
                                 : Point(far(rng), far(rng), far(rng));
      for (const std::size_t k : {std::size_t{1}, std::size_t{16}}) {
        std::uint32_t idx[16];
        float d2[16];
        const std::size_t n = b.knn(q, k, idx, d2);
        const std::vector<Hit> want = brute_knn(pts, q, k);
        ASSERT_EQ(n, want.size());
        for (std::size_t j = 0; j < n; ++j) {
          EXPECT_EQ(idx[j], want[j].i) << "cell " << cell << " query " << t << " k " << k << " rank " << j;
          EXPECT_EQ(d2[j], want[j].d2);
        }
      }
      EXPECT_EQ(b.nearest(q), brute_knn(pts, q, 1)[0].i);
    }
  }
}

TEST(PointBuckets, CoarsensCellsToTheReservedCountAndRefusesTooManyPoints) {
  std::mt19937 rng(3);
  const std::vector<Point> pts = sheet(rng, 500);
  cloud::PointBuckets b;
  b.reserve(pts.size(), 64);  // 200 mm box at 1 mm would be 8 million cells
  ASSERT_TRUE(b.build(pts, 1.f));
  EXPECT_GT(b.cell_mm(), 1.f);
  const Point q(10.f, -20.f, 5.f);
  std::uint32_t idx[4];
  float d2[4];
  ASSERT_EQ(b.knn(q, 4, idx, d2), 4u);
  const std::vector<Hit> want = brute_knn(pts, q, 4);
  for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(idx[j], want[j].i);
  // a non-finite query finds nothing
  EXPECT_EQ(b.knn(Point(std::nanf(""), 0.f, 0.f), 4, idx, d2), 0u);
  // fewer points than k: all of them
  const std::vector<Point> two{Point(0, 0, 0), Point(1, 0, 0)};
  ASSERT_TRUE(b.build(two, 1.f));
  EXPECT_EQ(b.knn(q, 4, idx, d2), 2u);
  // more than reserved: refused, and the index is empty
  std::vector<Point> many = pts;
  many.push_back(Point(0, 0, 0));
  EXPECT_FALSE(b.build(many, 1.f));
  EXPECT_TRUE(b.empty());
}

}  // namespace
}  // namespace ovicut
