// CentreLine (algo/plan/centre_line.hpp): the centroid of a surface by its
// contours' length, however densely each part was sampled, with strays in
// front of it and the filter's removed points on a sparse flank.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "algo/plan/centre_line.hpp"

namespace ovicut::plan {
namespace {

// The visible surface: an elliptic cylinder (semi-axes kA in x, kB in y,
// centred at (kCx, kCy)), the part with angle |phi| <= kPhiMax about +x (the
// back and both flanks; the belly open), z in [0, kH].
constexpr double kA = 120, kB = 170, kCx = 1400, kCy = 20, kH = 300, kPhiMax = 2.2;

Eigen::Vector2d on_curve(double phi) { return {kCx + kA * std::cos(phi), kCy + kB * std::sin(phi)}; }

// The true centroid of the surface: the arc's length-weighted centroid
// (a cylinder: every height alike), by a fine polyline.
Eigen::Vector2d true_centroid() {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  double len = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = on_curve(-kPhiMax + 2 * kPhiMax * i / n),
                          b = on_curve(-kPhiMax + 2 * kPhiMax * (i + 1) / n);
    const double l = (b - a).norm();
    m += l * 0.5 * (a + b);
    len += l;
  }
  return m / len;
}

// Points every `step` mm of arc length on the low-y flank (phi < 0) and
// every `step * sparse` on the high-y flank, every 2 mm in z, with noise.
std::vector<cloud::Point> sample(double step, double sparse, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<cloud::Point> out;
  for (double z = 0; z <= kH; z += 2.0)
    for (double phi = -kPhiMax; phi <= kPhiMax;) {
      const Eigen::Vector2d p = on_curve(phi);
      out.emplace_back(static_cast<float>(p.x() + noise(rng)), static_cast<float>(p.y() + noise(rng)),
                       static_cast<float>(z));
      const double ds = phi < 0 ? step : step * sparse;
      const double speed = std::hypot(kA * std::sin(phi), kB * std::cos(phi));
      phi += ds / speed;
    }
  return out;
}

Eigen::Vector2d mean_xy(const std::vector<cloud::Point>& pts) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& p : pts) m += p.head<2>().cast<double>();
  return m / static_cast<double>(pts.size());
}

TEST(CentreLine, TheSurfaceCentroidHoweverDenselyEachFlankWasSampled) {
  std::mt19937_64 rng(3);
  const std::vector<cloud::Point> pts = sample(1.0, 6.0, rng);  // the high-y flank 6 mm apart
  CentreLine cl;
  cl.reserve(pts.size());
  CentreEstimate e;
  ASSERT_TRUE(cl.estimate(pts, {}, 0.0, kH, e));
  const Eigen::Vector2d t = true_centroid();
  // the plain mean leans toward the dense flank by centimetres
  EXPECT_GT((mean_xy(pts) - t).norm(), 20.0);
  EXPECT_LT((e.centre - t).norm(), 0.5) << e.centre.transpose() << " truth " << t.transpose();
}

TEST(CentreLine, StraysInFrontAndTheFiltersRemovedFlankPoints) {
  std::mt19937_64 rng(4);
  std::vector<cloud::Point> pts = sample(2.0, 3.0, rng);
  // the outlier filter keeps the dense flank and the back; it removed the
  // sparse flank (phi > 1) and removes the strays
  std::vector<std::uint8_t> kept(pts.size(), 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double phi = std::atan2((pts[i].y() - kCy) / kB, (pts[i].x() - kCx) / kA);
    if (phi > 1.0) kept[i] = 0;
  }
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 600; ++i) {
    const double phi = kPhiMax * (2 * u(rng) - 1), out = 5 + 145 * u(rng);
    const Eigen::Vector2d p = on_curve(phi), n = Eigen::Vector2d(std::cos(phi) / kA, std::sin(phi) / kB).normalized();
    const Eigen::Vector2d s = p + out * n;
    pts.emplace_back(static_cast<float>(s.x()), static_cast<float>(s.y()), static_cast<float>(kH * u(rng)));
    kept.push_back(0);
  }
  CentreLine cl;
  cl.reserve(pts.size());
  CentreEstimate e;
  ASSERT_TRUE(cl.estimate(pts, kept, 0.0, kH, e));
  const Eigen::Vector2d t = true_centroid();
  EXPECT_LT((e.centre - t).norm(), 0.5) << e.centre.transpose() << " truth " << t.transpose();
  // the removed flank counts: on the kept points alone the centroid leaves by millimetres
  std::vector<cloud::Point> only_kept;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (kept[i]) only_kept.push_back(pts[i]);
  CentreEstimate k;
  ASSERT_TRUE(cl.estimate(only_kept, {}, 0.0, kH, k));
  EXPECT_GT((k.centre - t).norm(), 5.0);
}

TEST(CentreLine, MiddleThird) {
  const std::vector<cloud::Point> pts{{0, 0, 300}, {1, 1, 1200}, {2, 2, 600}};
  const MiddleThird m = middle_third(pts);
  EXPECT_DOUBLE_EQ(m.z_min, 300);
  EXPECT_DOUBLE_EQ(m.z_max, 1200);
  EXPECT_DOUBLE_EQ(m.lo, 600);
  EXPECT_DOUBLE_EQ(m.hi, 900);
}

}  // namespace
}  // namespace ovicut::plan
