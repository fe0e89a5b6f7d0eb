// Step 3b of the contour tracer (contour.hpp, contour_branches.cpp): visible
// surface the diameter chain passes by, a groove's wall, is followed; a
// shelf within the slab that does not meet the plane is not.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/plan/contour_fixture.hpp"

namespace ovicut {
namespace {

using Point = cloud::Point;
constexpr double kZ0 = 1000;

// The back: x = 1500, y -100..100; a vertical wall at heights z0-1..z0+1.
void add_back(std::vector<Point>& pts) {
  for (int y = -100; y <= 100; ++y)
    for (int dz = -1; dz <= 1; ++dz) pts.emplace_back(1500.0f, static_cast<float>(y), static_cast<float>(kZ0 + dz));
}

TEST(ContourBranch, AGroovesVisibleWallIsFollowedNotBridged) {
  std::vector<Point> pts;
  add_back(pts);
  // one wall of a groove at y = 20, from the back 60 mm inward (its other wall not seen)
  for (int x = 1440; x < 1500; ++x)
    for (int dz = -1; dz <= 1; ++dz) pts.emplace_back(static_cast<float>(x), 20.0f, static_cast<float>(kZ0 + dz));
  const auto [out, parts] = test::trace_slab(pts, kZ0);
  ASSERT_FALSE(out.empty());
  double deepest = 1e9;
  for (const auto& c : out) {
    deepest = std::min(deepest, c.p.x());
    const double off = std::min(std::abs(c.p.x() - 1500), std::abs(c.p.y() - 20));
    EXPECT_LT(off, 1.5) << c.p.transpose();  // on the back or on the wall
  }
  EXPECT_LT(deepest, 1446.0);  // down the wall to (near) its end
  EXPECT_EQ(parts, 2);         // then across the unseen side: a gap, a new part
  EXPECT_LT(out.front().p.y(), -95);
  EXPECT_GT(out.back().p.y(), 95);
}

TEST(ContourBranch, AShelfThatDoesNotMeetThePlaneIsNotFollowed) {
  std::vector<Point> pts;
  add_back(pts);
  // a horizontal shelf 2.5 mm above the plane (inside the 3 mm slab), 60 mm deep
  for (int x = 1440; x < 1500; ++x)
    for (int y = 15; y <= 25; ++y) pts.emplace_back(static_cast<float>(x), static_cast<float>(y), kZ0 + 2.5f);
  const auto [out, parts] = test::trace_slab(pts, kZ0);
  ASSERT_FALSE(out.empty());
  for (const auto& c : out) EXPECT_GT(c.p.x(), 1490.0) << c.p.transpose();
  EXPECT_EQ(parts, 1);
}

}  // namespace
}  // namespace ovicut
