// A cut path's ends continued over sparsely seen surface (sparse_end.hpp):
// a flank the outlier filter thinned out is followed to its visible edge,
// a stray beside an end is not.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/plan/contour_fixture.hpp"

namespace ovicut {
namespace {

using Point = cloud::Point;

// Points on the circle (1400, 0, r) from angle th0 to th1, every step mm, at heights z-1..z+1.
std::vector<Point> arc(double r, double th0, double th1, double z, double step) {
  std::vector<Point> pts;
  const int n = static_cast<int>(std::abs(th1 - th0) * r / step);
  for (int i = 0; i <= n; ++i)
    for (int dz = -1; dz <= 1; ++dz) {
      const double th = th0 + (th1 - th0) * i / n;
      pts.emplace_back(static_cast<float>(1400 + r * std::cos(th)), static_cast<float>(r * std::sin(th)),
                       static_cast<float>(z + dz));
    }
  return pts;
}

double angle_of(const plan::ContourPoint& c) { return std::atan2(c.p.y(), c.p.x() - 1400); }

using test::Traced;

Traced trace(const std::vector<Point>& slab, const std::vector<Point>& sparse) {
  return test::trace_slab(slab, 1000, sparse);
}

TEST(SparseEnd, AFlankSeenSparselyIsFollowedToItsVisibleEdge) {
  const auto dense = arc(150, -1.2, 1.2, 1000, 1.0);
  // the flank beyond +1.2 rad, one point every 6 mm (grazing scan lines), 120 mm of it
  const auto sparse = arc(150, 1.2, 2.0, 1000, 6.0);
  const Traced without = trace(dense, {});
  const Traced with = trace(dense, sparse);
  ASSERT_FALSE(without.out.empty());
  ASSERT_FALSE(with.out.empty());
  EXPECT_NEAR(angle_of(without.out.back()), 1.2, 0.03);  // stops where the dense points stop
  // 80 mm is the longest continuation: 1.2 rad + 80 / 150
  EXPECT_GT(angle_of(with.out.back()), 1.2 + 0.8 * 80.0 / 150);
  EXPECT_NEAR(angle_of(with.out.front()), -1.2, 0.03);  // nothing sparse at the other end
  for (const auto& c : with.out) EXPECT_NEAR(std::hypot(c.p.x() - 1400, c.p.y()), 150, 1.0);
  EXPECT_EQ(with.parts, 1);
}

TEST(SparseEnd, AStrayBesideAnEndIsNotFollowed) {
  const auto dense = arc(150, -1.2, 1.2, 1000, 1.0);
  // strays 15 and 25 mm outward of the high-y end, across the path's direction
  std::vector<Point> strays;
  for (const double dr : {15.0, 25.0})
    strays.emplace_back(static_cast<float>(1400 + (150 + dr) * std::cos(1.2)),
                        static_cast<float>((150 + dr) * std::sin(1.2)), 1000.0f);
  const Traced with = trace(dense, strays);
  ASSERT_FALSE(with.out.empty());
  EXPECT_NEAR(angle_of(with.out.back()), 1.2, 0.03);
  for (const auto& c : with.out) EXPECT_NEAR(std::hypot(c.p.x() - 1400, c.p.y()), 150, 1.0);
}

TEST(SparseEnd, ShortKeptPiecesOutOnTheFlankAreJoinedThroughTheSparsePoints) {
  auto dense = arc(150, -1.2, 1.2, 1000, 1.0);
  // beyond a 20 mm sparse stretch, a 15 mm kept piece (too short to be a part), then sparse again
  const auto piece = arc(150, 1.2 + 20.0 / 150, 1.2 + 35.0 / 150, 1000, 1.0);
  dense.insert(dense.end(), piece.begin(), piece.end());
  auto sparse = arc(150, 1.2, 1.2 + 20.0 / 150, 1000, 5.0);
  const auto tail = arc(150, 1.2 + 35.0 / 150, 1.2 + 60.0 / 150, 1000, 5.0);
  sparse.insert(sparse.end(), tail.begin(), tail.end());
  const Traced with = trace(dense, sparse);
  ASSERT_FALSE(with.out.empty());
  EXPECT_NEAR(angle_of(with.out.back()), 1.2 + 60.0 / 150, 0.04);
  EXPECT_EQ(with.parts, 1);
}

}  // namespace
}  // namespace ovicut
