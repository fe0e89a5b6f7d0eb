// The transit route (algo/plan/transit.hpp): the shortest way round the
// route box in plan view, height changed along the way, every segment and
// every via's blend outside the grown box; a shortcut through the box is
// refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "algo/plan/transit.hpp"

namespace ovicut::plan {
namespace {

// A carcass's grown box in {O2}, long in y as the shipped carcasses are.
const GrownBox kBox{Vec3(1100, -300, 600), Vec3(1500, 300, 1700)};
constexpr double kMargin = 160, kZone = 100;

std::vector<ToolPose> route(const Vec3& retract, const Vec3& out, const Vec3& approach, const Vec3& in,
                            double zone = kZone) {
  std::vector<ToolPose> via;
  via.reserve(kMaxTransitVias);
  EXPECT_TRUE(plan_transit(retract, out, approach, in, kBox, kMargin, zone, via));
  return via;
}

double length(const Vec3& retract, const std::vector<ToolPose>& via, const Vec3& approach) {
  double s = 0;
  Vec3 p = retract;
  for (const ToolPose& v : via) {
    s += (v.p - p).norm();
    p = v.p;
  }
  return s + (approach - p).norm();
}

GrownBox widened(const GrownBox& b, double m) { return {b.min - Vec3(m, m, 0), b.max + Vec3(m, m, 0)}; }

// Every segment between vias, and the legs to an end outside, miss both
// boxes; every via keeps its zone from the grown box.
void expect_clear(const Vec3& retract, const std::vector<ToolPose>& via, const Vec3& approach) {
  const GrownBox rb = widened(kBox, kMargin);
  for (std::size_t i = 0; i + 1 < via.size(); ++i) {
    EXPECT_FALSE(kBox.segment_hits(via[i].p, via[i + 1].p)) << "segment " << i;
    EXPECT_FALSE(rb.segment_hits(via[i].p, via[i + 1].p)) << "segment " << i;
  }
  for (const ToolPose& v : via) {
    EXPECT_FALSE(rb.contains(v.p));
    const Vec3 gap = (kBox.min - v.p).cwiseMax(v.p - kBox.max).cwiseMax(Vec3::Zero());
    EXPECT_GE(gap.norm(), kZone);
  }
  EXPECT_TRUE(transit_clear(retract, via, approach, kBox, kZone));
}

TEST(Transit, HighYEndToLowYStartGoesRoundTheNearEndFace) {
  // A horizontal cut ends on the high-y flank, the next starts on the low-y
  // flank 150 mm higher: round the box by its short side (x, 400 mm + the
  // margins), not the long one, past its two corners there.
  const Vec3 retract(1180, 280, 1000), approach(1180, -280, 1150);
  const auto via = route(retract, Vec3::UnitY(), approach, -Vec3::UnitY());
  ASSERT_EQ(via.size(), 4U);  // exit, two corners, entry
  EXPECT_NEAR(via[1].p.x(), kBox.min.x() - kMargin, 1e-9);
  EXPECT_NEAR(via[2].p.x(), kBox.min.x() - kMargin, 1e-9);
  EXPECT_NEAR(via[1].p.y(), kBox.max.y() + kMargin, 1e-9);
  EXPECT_NEAR(via[2].p.y(), kBox.min.y() - kMargin, 1e-9);
  expect_clear(retract, via, approach);
}

TEST(Transit, TheShorterWayRoundOnEitherSide) {
  // The same move near the high-x face goes round that face instead.
  const Vec3 retract(1450, 280, 1000), approach(1450, -280, 1000);
  const auto via = route(retract, Vec3::UnitY(), approach, -Vec3::UnitY());
  ASSERT_EQ(via.size(), 4U);
  EXPECT_NEAR(via[1].p.x(), kBox.max.x() + kMargin, 1e-9);
  EXPECT_NEAR(via[2].p.x(), kBox.max.x() + kMargin, 1e-9);
  // exit 181 mm, 2 x 210 mm to and from the face (1 mm out), 920 mm along it, entry 181 mm
  EXPECT_NEAR(length(retract, via, approach), 2 * 181.0 + 2 * 210.0 + 920.0, 0.01);
  expect_clear(retract, via, approach);
}

TEST(Transit, HeightChangesAlongTheWayNotOnAVerticalLeg) {
  const Vec3 retract(1180, 280, 1000), approach(1180, -280, 1300);
  const auto via = route(retract, Vec3::UnitY(), approach, -Vec3::UnitY());
  ASSERT_EQ(via.size(), 4U);
  // Strictly rising from via to via: no level walk, no vertical leg.
  for (std::size_t i = 0; i + 1 < via.size(); ++i) EXPECT_LT(via[i].p.z(), via[i + 1].p.z()) << i;
  EXPECT_NEAR(via.front().p.z(), retract.z(), 1e-9);
  EXPECT_NEAR(via.back().p.z(), approach.z(), 1e-9);
  // Shorter than walking level and then climbing by the difference.
  double level = 0;
  for (std::size_t i = 0; i + 1 < via.size(); ++i) level += (via[i + 1].p.head<2>() - via[i].p.head<2>()).norm();
  const double legs = (via.front().p - retract).norm() + (approach - via.back().p).norm();
  EXPECT_LT(length(retract, via, approach), legs + level + (approach.z() - retract.z()) - 1.0);
  expect_clear(retract, via, approach);
}

TEST(Transit, SameSideNeedsNoCorner) {
  // Cut 2 ends at a on the low-y flank; a cut starting there too.
  const Vec3 retract(1200, -280, 800), approach(1250, -280, 1100);
  const auto via = route(retract, -Vec3::UnitY(), approach, -Vec3::UnitY());
  ASSERT_EQ(via.size(), 2U);  // exit and entry only
  for (const ToolPose& v : via) EXPECT_NEAR(v.p.y(), kBox.min.y() - kMargin - 1.0, 1e-6);
  expect_clear(retract, via, approach);
}

TEST(Transit, CutsTheCornerWhereTheSegmentClearsTheBox) {
  // From outside the route box (low x, low y) to beside it on the high-x
  // side: the straight line cuts the box's corner, the route passes that
  // one corner and no other.
  const Vec3 retract(900, -500, 1000), approach(1560, -250, 1000);
  ASSERT_TRUE(widened(kBox, kMargin).segment_hits(retract, approach));
  std::vector<ToolPose> via;
  via.reserve(kMaxTransitVias);
  ASSERT_TRUE(plan_transit(retract, -Vec3::UnitY(), approach, Vec3::UnitX(), kBox, kMargin, kZone, via));
  // the retract is outside: no exit via; the corner (max x, min y); the entry on the x = max face
  ASSERT_EQ(via.size(), 2U);
  EXPECT_NEAR(via[0].p.x(), kBox.max.x() + kMargin, 1e-9);
  EXPECT_NEAR(via[0].p.y(), kBox.min.y() - kMargin, 1e-9);
  EXPECT_NEAR(via[1].p.x(), kBox.max.x() + kMargin + 1.0, 1e-6);
  EXPECT_FALSE(kBox.segment_hits(retract, via[0].p));
  expect_clear(retract, via, approach);
}

TEST(Transit, AShortcutThroughTheBoxIsRefused) {
  // The straight move from the high-y exit to the low-y entry crosses the
  // box: transit_clear refuses it, and refuses a via inside its zone.
  const Vec3 retract(1180, 280, 1000), approach(1180, -280, 1150);
  std::vector<ToolPose> shortcut(2);
  shortcut[0].p = Vec3(1180, 461, 1000);
  shortcut[1].p = Vec3(1180, -461, 1150);
  EXPECT_TRUE(kBox.segment_hits(shortcut[0].p, shortcut[1].p));
  EXPECT_FALSE(transit_clear(retract, shortcut, approach, kBox, 0));
  // The route planned instead goes round, and is clear.
  const auto via = route(retract, Vec3::UnitY(), approach, -Vec3::UnitY());
  EXPECT_GT(via.size(), 2U);
  EXPECT_TRUE(transit_clear(retract, via, approach, kBox, kZone));
  // A via 50 mm off the box is outside it but inside a 100 mm blend.
  std::vector<ToolPose> near(1);
  near[0].p = Vec3(1300, kBox.max.y() + 50, 1000);
  EXPECT_TRUE(transit_clear(Vec3(1300, 280, 1000), near, Vec3(1320, 280, 1000), kBox, 0));
  EXPECT_FALSE(transit_clear(Vec3(1300, 280, 1000), near, Vec3(1320, 280, 1000), kBox, kZone));
  // A blend wider than the margin cannot be kept outside: no route.
  std::vector<ToolPose> none;
  none.reserve(kMaxTransitVias);
  EXPECT_FALSE(plan_transit(retract, Vec3::UnitY(), approach, -Vec3::UnitY(), kBox, 60, kZone, none));
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace ovicut::plan
