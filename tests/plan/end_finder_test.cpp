// EndFinder (algo/plan/end_finder.hpp): the band centroid by area on
// a rounded end sampled unevenly, the far end the filter removed put back,
// strays not.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "algo/plan/end_finder.hpp"
#include "algo/plan/landmarks.hpp"

namespace ovicut::plan {
namespace {

constexpr double kR = 22.0;     // end radius
constexpr double kFar = 300.0;  // the end's centre, along +y from the centre line at the origin

// n points spread evenly by area over the sphere (a Fibonacci lattice),
// those on the outer side (y beyond the centre) with z >= z_min only.
void add_sphere(std::vector<cloud::Point>& out, int n, double z_min, double turn) {
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), a = golden * i + turn;
    const Vec3 p(kR * r * std::cos(a), kFar + kR * r * std::sin(a), kR * z);
    if (p.y() >= kFar && p.z() >= z_min) out.emplace_back(p.cast<float>());
  }
}

TipEstimate find(const std::vector<cloud::Point>& pts, const std::vector<std::uint8_t>& kept, double d_filtered) {
  EndFinder f;
  f.reserve(EndFinder::kMaxCandidates);
  TipEstimate t;
  EXPECT_EQ(f.find(TipCloud{pts, kept}, Eigen::Vector2d::Zero(), -100, 100, 1, d_filtered, 5.0, t), TipStatus::Ok);
  return t;
}

TEST(ForelegTip, BandCentroidByAreaNotByPointCount) {
  // the upper half seen by three scans, the lower by one: three times the
  // points above the end's centre; the band is symmetric, so its centroid by
  // area is at the centre's height, z = 0. The k-th neighbour's distance
  // blends the two densities across the jump (measured 0.75 mm on this worst
  // case, a jump through the band's middle), the plain mean is ~4 mm off.
  std::vector<cloud::Point> pts;
  add_sphere(pts, 9000, -kR, 0.0);
  add_sphere(pts, 9000, 0.0, 0.7);
  add_sphere(pts, 9000, 0.0, 1.9);
  const TipEstimate t = find(pts, {}, kFar + kR);
  EXPECT_NEAR(t.tip.z(), 0.0, 1.0);
  EXPECT_NEAR(t.d_max, kFar + kR, 0.2);
  // the plain mean of the same band leans toward the upper half (the check
  // above would fail on it)
  double s = 0;
  int n = 0;
  for (const auto& p : pts)
    if (std::hypot(p.x(), p.y()) >= t.d_max - 5.0) s += p.z(), ++n;
  EXPECT_GT(s / n, 3.0);
}

TEST(ForelegTip, FarEndRemovedByTheFilterIsPutBackStraysAreNot) {
  std::vector<cloud::Point> pts;
  add_sphere(pts, 9000, -kR, 0.0);
  std::vector<std::uint8_t> kept(pts.size(), 1);
  // the filter removed the last 1.5 mm of the end (sparse, grazing)
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (std::hypot(pts[i].x(), pts[i].y()) > kFar + kR - 1.5) kept[i] = 0;
  // and strays 6 mm and more beyond the end, removed too
  for (int k = 0; k < 6; ++k) {
    pts.emplace_back(static_cast<float>(-10 + 4 * k), static_cast<float>(kFar + kR + 6 + 3 * k), 0.0f);
    kept.push_back(0);
  }
  const TipEstimate t = find(pts, kept, kFar + kR - 1.5);
  EXPECT_NEAR(t.d_max, kFar + kR, 0.2);  // not 1.5 mm short, not at a stray
  EXPECT_NEAR(t.tip.z(), 0.0, 0.3);
  // without putting back, the band would start 1.5 mm further in
  std::vector<cloud::Point> kept_only;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (kept[i]) kept_only.push_back(pts[i]);
  EXPECT_LT(find(kept_only, {}, kFar + kR - 1.5).d_max, kFar + kR - 1.0);
}

// A whole band on a round end: the fitted end is the sphere, the centroid at
// its centre's height, the tip not refused.
TEST(TipBand, WholeBandIsNotRefused) {
  std::vector<cloud::Point> pts;
  add_sphere(pts, 9000, -kR, 0.0);
  const TipEstimate t = find(pts, {}, kFar + kR);
  ASSERT_TRUE(t.end_fitted);
  EXPECT_NEAR(t.end_radius, kR, 0.3);
  EXPECT_NEAR(t.end_centre.z(), 0.0, 0.2);
  EXPECT_NEAR(t.centroid_shift_z, 0.0, 0.3);
  EXPECT_TRUE(check_tip_band(t, 1, PlanParams{}).has_value());
}

// A hole over the lower half of the band (the rest of the end seen): the
// centroid rises by ~4 a / (3 pi) (a ~ 14 mm, the band's radius across);
// the fitted end still finds the centre, so the shift shows it and the tip
// is refused naming the side and why.
TEST(TipBand, BandWithItsLowerHalfHiddenIsRefused) {
  std::vector<cloud::Point> all, pts;
  add_sphere(all, 9000, -kR, 0.0);
  for (const auto& p : all)
    if (!(p.z() < 0 && std::hypot(p.x(), p.y()) >= kFar + kR - 5.5)) pts.push_back(p);
  const TipEstimate t = find(pts, {}, kFar + kR);
  ASSERT_TRUE(t.end_fitted);
  EXPECT_GT(t.tip.z(), 3.0);  // what the refusal keeps out of a plan
  EXPECT_NEAR(t.end_centre.z(), 0.0, 1.0);
  EXPECT_NEAR(t.centroid_shift_z, t.tip.z(), 1.0);
  const auto r = check_tip_band(t, 1, PlanParams{});
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, PlanErrorCode::LandmarkUnsupported);
  const std::string m = r.error().message.data();
  EXPECT_EQ(m.rfind("foreleg tip on the high-y side not supported", 0), 0u) << m;
  EXPECT_NE(m.find("lower part is not seen"), std::string::npos) << m;
}

// A scanner at pos looking at the end's far point ({S} in {O2}: +z the
// optical axis).
Pose scanner_at(const Vec3& pos) {
  const Vec3 z = (Vec3(0, kFar + kR, 0) - pos).normalized();
  const Vec3 x = z.cross(Vec3::UnitX()).normalized(), y = z.cross(x);
  Pose T;
  T.R.col(0) = x;
  T.R.col(1) = y;
  T.R.col(2) = z;
  T.t = pos;
  return T;
}

// The band's lower half missing (tip 3+ mm up, as above), checked against
// one scan pose: seen by it, the missing half is a hole and the tip is
// refused as one; where no pose sees it (a scanner straight above: the
// lower half faces away), the truth lacks it too and the tip stands.
// occluder: more of the cloud (not near the end), in the rays' way or not.
TipEstimate lower_half_missing_checked(const Pose& scanner, const PlanParams& prm,
                                       const std::vector<cloud::Point>& occluder = {}) {
  std::vector<cloud::Point> all, pts;
  add_sphere(all, 9000, -kR, 0.0);
  for (const auto& p : all)
    if (!(p.z() < 0 && std::hypot(p.x(), p.y()) >= kFar + kR - 5.5)) pts.push_back(p);
  EndFinder f;
  f.reserve(EndFinder::kMaxCandidates);
  TipEstimate t;
  EXPECT_EQ(f.find(TipCloud{pts, {}}, Eigen::Vector2d::Zero(), -100, 100, 1, kFar + kR, prm.tip_band_mm, t),
            TipStatus::Ok);
  TipVisibility view;
  view.reserve(4, std::size_t{1} << 20);
  const std::array<Pose, 1> poses{scanner};
  EXPECT_TRUE(view.set_scanners(poses));
  std::vector<cloud::Point> cloud = pts;
  cloud.insert(cloud.end(), occluder.begin(), occluder.end());
  check_band_against_scans(view, cloud, f, Eigen::Vector2d::Zero(), prm, t);
  return t;
}

TEST(TipBand, LowerHalfMissingWhereAScanPoseSeesItIsRefusedAsAHole) {
  const PlanParams prm;
  // 500 mm out and 350 mm below the end: the lower half faces it
  const TipEstimate t = lower_half_missing_checked(scanner_at(Vec3(0, kFar + kR + 500, -350)), prm);
  ASSERT_GT(t.centroid_shift_z, prm.max_tip_centroid_shift_mm);
  ASSERT_TRUE(t.hole_checked);
  EXPECT_GT(t.missing_seen_mm2, 0.3 * t.missing_mm2);
  EXPECT_LT(t.hole_shift_z, -prm.max_tip_hole_shift_mm);  // filling it would move the tip down
  const auto r = check_tip_band(t, 1, prm);
  ASSERT_FALSE(r.has_value());
  const std::string m = r.error().message.data();
  EXPECT_EQ(m.rfind("foreleg tip on the high-y side not supported: a hole in the scans", 0), 0u) << m;
}

TEST(TipBand, LowerHalfMissingWhereNoScanPoseSeesItIsAccepted) {
  const PlanParams prm;
  const TipEstimate t = lower_half_missing_checked(scanner_at(Vec3(0, kFar + kR, 600)), prm);
  ASSERT_GT(t.centroid_shift_z, prm.max_tip_centroid_shift_mm);
  ASSERT_TRUE(t.hole_checked);
  EXPECT_GT(t.missing_mm2, 0.0);
  EXPECT_EQ(t.missing_seen_mm2, 0.0);
  EXPECT_TRUE(check_tip_band(t, 1, prm).has_value());
}

// The same scanner with a plate of the cloud half way to it: its rays to
// the missing half are blocked, so no pose sees that half and it stands.
TEST(TipBand, LowerHalfMissingBehindAnOccluderIsAccepted) {
  const PlanParams prm;
  const Vec3 pos(0, kFar + kR + 500, -350), mid = 0.5 * (pos + Vec3(0, kFar + kR, 0));
  const Vec3 a = (pos - mid).normalized().cross(Vec3::UnitX()).normalized(), b = Vec3::UnitX();
  std::vector<cloud::Point> plate;
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) plate.emplace_back((mid + 2.0 * i * a + 2.0 * j * b).cast<float>());
  const TipEstimate t = lower_half_missing_checked(scanner_at(pos), prm, plate);
  ASSERT_TRUE(t.hole_checked);
  EXPECT_GT(t.missing_mm2, 0.0);
  EXPECT_EQ(t.missing_seen_mm2, 0.0);
  EXPECT_TRUE(check_tip_band(t, 1, prm).has_value());
}

// The end's far cap (its last 6 mm) missing and the band's lower half too:
// a scanner straight above sees the far cap's upper part but not the lower
// half (it faces away from it). The hole hides the true extreme, so the tip is
// refused as such, though the band's own mirror is seen by no pose.
TEST(TipBand, FarCapMissingWhereAScanPoseSeesItIsRefusedAsHidingTheEnd) {
  constexpr double kCap = 6.0;
  std::vector<cloud::Point> all, pts;
  add_sphere(all, 9000, -kR, 0.0);
  for (const auto& p : all) {
    const double d = std::hypot(p.x(), p.y());
    if (d > kFar + kR - kCap || (p.z() < 0 && d >= kFar + kR - kCap - 5.5)) continue;
    pts.push_back(p);
  }
  const PlanParams prm;
  EndFinder f;
  f.reserve(EndFinder::kMaxCandidates);
  TipEstimate t;
  ASSERT_EQ(f.find(TipCloud{pts, {}}, Eigen::Vector2d::Zero(), -100, 100, 1, kFar + kR - kCap, prm.tip_band_mm, t),
            TipStatus::Ok);
  TipVisibility view;
  view.reserve(4, std::size_t{1} << 20);
  const std::array<Pose, 1> poses{scanner_at(Vec3(0, kFar + kR, 600))};
  ASSERT_TRUE(view.set_scanners(poses));
  check_band_against_scans(view, pts, f, Eigen::Vector2d::Zero(), prm, t);
  ASSERT_GT(t.centroid_shift_z, prm.max_tip_centroid_shift_mm);
  ASSERT_TRUE(t.hole_checked);
  EXPECT_LE(std::abs(t.hole_shift_z), prm.max_tip_hole_shift_mm);  // not the mirror's rule
  EXPECT_GT(t.beyond_seen_mm2, prm.max_tip_beyond_seen_mm2);
  const auto r = check_tip_band(t, 1, prm);
  ASSERT_FALSE(r.has_value());
  const std::string m = r.error().message.data();
  EXPECT_NE(m.find("hides its end"), std::string::npos) << m;
}

TEST(ExtremeHeight, LowestEndRemovedByTheFilterIsPutBackStraysAreNot) {
  // a rounded neck's end: the lower half of a sphere of 50 mm about the
  // centre line, its lowest 2.5 mm removed by the filter, strays below it
  constexpr double kNeck = 50.0;
  std::vector<cloud::Point> pts;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < 20000; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / 20000, r = std::sqrt(1.0 - z * z), a = golden * i;
    if (z < 0) pts.emplace_back(Vec3(kNeck * r * std::cos(a), kNeck * r * std::sin(a), kNeck * z).cast<float>());
  }
  std::vector<std::uint8_t> kept(pts.size(), 1);
  double z_filtered = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].z() < -kNeck + 2.5)
      kept[i] = 0;
    else
      z_filtered = std::min(z_filtered, static_cast<double>(pts[i].z()));
  for (int k = 0; k < 6; ++k) {
    pts.emplace_back(static_cast<float>(-15 + 6 * k), 0.0f, static_cast<float>(-kNeck - 6 - 2 * k));
    kept.push_back(0);
  }
  EndFinder f;
  f.reserve(EndFinder::kMaxCandidates);
  EndFinder::Extreme e;
  ASSERT_EQ(f.extreme_z(TipCloud{pts, kept}, Eigen::Vector2d::Zero(), 150.0, z_filtered, -1, 1.0, e), TipStatus::Ok);
  EXPECT_GT(z_filtered, -kNeck + 2.0);  // what the filtered cloud alone gives
  EXPECT_NEAR(e.z, -kNeck, 0.2);        // put back, and not at a stray
  EXPECT_GT(e.points, 4u);
}

}  // namespace
}  // namespace ovicut::plan
