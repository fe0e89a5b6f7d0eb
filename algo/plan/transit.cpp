#include "algo/plan/transit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "algo/plan/tool_frame.hpp"

namespace ovicut::plan {

bool GrownBox::segment_hits(const Vec3& a, const Vec3& b) const {
  double t0 = 0, t1 = 1;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (a[i] <= min[i] || a[i] >= max[i]) return false;
      continue;
    }
    double ta = (min[i] - a[i]) / d[i], tb = (max[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}

namespace {

// Leaves the box from p along d (unit); returns p itself if p is outside.
Vec3 exit_point(const Vec3& p, const Vec3& d, const GrownBox& b, double margin) {
  if (!b.contains(p)) return p;
  double t = std::numeric_limits<double>::max();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 1e-9) t = std::min(t, (b.max[i] - p[i]) / d[i]);
    if (d[i] < -1e-9) t = std::min(t, (b.min[i] - p[i]) / d[i]);
  }
  if (t == std::numeric_limits<double>::max()) t = 0;
  return p + d * (t + margin);
}

// Perimeter coordinate of a point on the footprint rectangle [lo, hi] (x-y):
// 0 at (lo.x, lo.y), counter-clockwise, in mm.
double perimeter_coord(const Eigen::Vector2d& q, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double w = hi.x() - lo.x(), h = hi.y() - lo.y();
  const double dl = std::abs(q.x() - lo.x()), dr = std::abs(q.x() - hi.x());
  const double db = std::abs(q.y() - lo.y()), dt = std::abs(q.y() - hi.y());
  const double m = std::min({dl, dr, db, dt});
  if (m == db) return std::clamp(q.x() - lo.x(), 0.0, w);
  if (m == dr) return w + std::clamp(q.y() - lo.y(), 0.0, h);
  if (m == dt) return w + h + std::clamp(hi.x() - q.x(), 0.0, w);
  return 2 * w + h + std::clamp(hi.y() - q.y(), 0.0, h);
}

ToolPose via_pose(const Vec3& p, const GrownBox& b) {
  const Vec3 axis((b.min.x() + b.max.x()) / 2, (b.min.y() + b.max.y()) / 2, p.z());
  Vec3 z = axis - p;
  z.z() = 0;
  if (z.norm() < 1e-9) z = -Vec3::UnitX();
  z.normalize();
  const Vec3 y = -Vec3::UnitZ();
  const Vec3 x = y.cross(z);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  ToolPose t;
  t.p = p;
  t.q = to_quat(R);
  return t;
}

}  // namespace

void plan_transit(const Vec3& retract, const Vec3& retract_out, const Vec3& approach, const Vec3& approach_out,
                  const GrownBox& box, double margin_mm, std::vector<ToolPose>& via) {
  // Leave horizontally, through a side face, so both ends are outside the footprint.
  auto horiz = [](Vec3 d) {
    d.z() = 0;
    return d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3(Vec3::UnitX());
  };
  const Vec3 e1 = exit_point(retract, horiz(retract_out), box, margin_mm);
  const Vec3 e2 = exit_point(approach, horiz(approach_out), box, margin_mm);
  auto put = [&](const Vec3& p) {
    if (via.size() < via.capacity()) via.push_back(via_pose(p, box));
  };
  if (e1 != retract) put(e1);
  if (!box.segment_hits(e1, e2)) {
    if (e2 != approach) put(e2);
    return;
  }
  const Eigen::Vector2d lo = box.min.head<2>() - Eigen::Vector2d::Constant(margin_mm);
  const Eigen::Vector2d hi = box.max.head<2>() + Eigen::Vector2d::Constant(margin_mm);
  const double w = hi.x() - lo.x(), h = hi.y() - lo.y(), per = 2 * (w + h);
  const std::array<Eigen::Vector2d, 4> corner{lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
  const std::array<double, 4> corner_s{0, w, w + h, 2 * w + h};
  const double s1 = perimeter_coord(e1.head<2>(), lo, hi), s2 = perimeter_coord(e2.head<2>(), lo, hi);
  double fwd = s2 - s1;
  if (fwd < 0) fwd += per;
  const bool ccw = fwd <= per - fwd;
  // corners passed on the way, in travel order
  std::array<std::pair<double, int>, 4> passed{};
  int np = 0;
  for (int i = 0; i < 4; ++i) {
    double d = ccw ? corner_s[static_cast<std::size_t>(i)] - s1 : s1 - corner_s[static_cast<std::size_t>(i)];
    if (d < 0) d += per;
    const double total = ccw ? fwd : per - fwd;
    if (d > 1e-9 && d < total - 1e-9) passed[static_cast<std::size_t>(np++)] = {d, i};
  }
  for (int i = 1; i < np; ++i)  // insertion sort (at most 4)
    for (int j = i; j > 0 && passed[static_cast<std::size_t>(j)].first < passed[static_cast<std::size_t>(j - 1)].first;
         --j)
      std::swap(passed[static_cast<std::size_t>(j)], passed[static_cast<std::size_t>(j - 1)]);
  for (int k = 0; k < np; ++k) {
    const Eigen::Vector2d& c = corner[static_cast<std::size_t>(passed[static_cast<std::size_t>(k)].second)];
    put(Vec3(c.x(), c.y(), e1.z()));
  }
  const Vec3 over(e2.x(), e2.y(), e1.z());
  if (std::abs(e2.z() - e1.z()) > 1e-6) put(over);
  if (e2 != approach) put(e2);
}

}  // namespace ovicut::plan
