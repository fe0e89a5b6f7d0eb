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
double distance_to(const GrownBox& b, const Vec3& p) {
  return (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero()).norm();
}
}  // namespace

bool transit_clear(const Vec3& retract, std::span<const ToolPose> via, const Vec3& approach, const GrownBox& box,
                   double zone_mm) {
  const bool retract_in = box.contains(retract), approach_in = box.contains(approach);
  if (via.empty()) return !retract_in && !approach_in && !box.segment_hits(retract, approach);
  for (const ToolPose& v : via)
    if (box.contains(v.p) || distance_to(box, v.p) < zone_mm) return false;
  for (std::size_t i = 0; i + 1 < via.size(); ++i)
    if (box.segment_hits(via[i].p, via[i + 1].p)) return false;
  if (!retract_in && box.segment_hits(retract, via.front().p)) return false;
  if (!approach_in && box.segment_hits(via.back().p, approach)) return false;
  return true;
}

namespace {

// Leaves the box from p along d (unit) and `beyond` further; p itself if p is outside.
Vec3 exit_point(const Vec3& p, const Vec3& d, const GrownBox& b, double beyond) {
  if (!b.contains(p)) return p;
  double t = std::numeric_limits<double>::max();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 1e-9) t = std::min(t, (b.max[i] - p[i]) / d[i]);
    if (d[i] < -1e-9) t = std::min(t, (b.min[i] - p[i]) / d[i]);
  }
  if (t == std::numeric_limits<double>::max()) t = 0;
  return p + d * (t + beyond);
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

// The exit and entry points leave the route box by this much, so the
// footprint's own edges (a corner to the next) are visible from them.
constexpr double kBeyondMm = 1.0;
// Plan-view visibility is judged against the footprint shrunk by this much:
// a segment along an edge of the footprint grazes it without entering.
constexpr double kGrazeMm = 1e-3;

// The shortest plan-view route from node 0 (exit) to node 5 (entry) over
// the footprint's corners (nodes 1..4): Dijkstra on six nodes; returns the
// node sequence, ends included.
struct NodeRoute {
  std::array<int, 6> node{};
  int n = 0;
};

NodeRoute shortest_route(const std::array<Vec3, 6>& pt, const GrownBox& footprint) {
  std::array<double, 6> dist{};
  std::array<int, 6> prev{};
  std::array<bool, 6> done{};
  dist.fill(std::numeric_limits<double>::infinity());
  prev.fill(-1);
  dist[0] = 0;
  for (int round = 0; round < 6; ++round) {
    int u = -1;
    for (int i = 0; i < 6; ++i)
      if (!done[static_cast<std::size_t>(i)] &&
          (u < 0 || dist[static_cast<std::size_t>(i)] < dist[static_cast<std::size_t>(u)]))
        u = i;
    const auto su = static_cast<std::size_t>(u);
    if (!std::isfinite(dist[su])) break;
    done[su] = true;
    for (std::size_t v = 0; v < 6; ++v) {
      if (done[v] || footprint.segment_hits(pt[su], pt[v])) continue;
      const double d = dist[su] + (pt[v] - pt[su]).norm();
      if (d < dist[v]) {
        dist[v] = d;
        prev[v] = u;
      }
    }
  }
  NodeRoute r;
  if (!std::isfinite(dist[5])) return r;
  for (int v = 5; v >= 0; v = prev[static_cast<std::size_t>(v)]) r.node[static_cast<std::size_t>(r.n++)] = v;
  std::reverse(r.node.begin(), r.node.begin() + r.n);
  return r;
}

}  // namespace

bool plan_transit(const Vec3& retract, const Vec3& retract_out, const Vec3& approach, const Vec3& approach_out,
                  const GrownBox& box, double margin_mm, double zone_mm, std::vector<ToolPose>& via) {
  // Leave horizontally, through a side face, so both ends are outside the footprint.
  auto horiz = [](Vec3 d) {
    d.z() = 0;
    return d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3(Vec3::UnitX());
  };
  const Vec3 widen(margin_mm, margin_mm, 0);
  const GrownBox route_box{box.min - widen, box.max + widen};
  const Vec3 e1 = exit_point(retract, horiz(retract_out), route_box, kBeyondMm);
  const Vec3 e2 = exit_point(approach, horiz(approach_out), route_box, kBeyondMm);
  // Plan view: every point at height 0, the footprint unbounded in z.
  constexpr double kTall = 1e9;
  const GrownBox footprint{Vec3(route_box.min.x() + kGrazeMm, route_box.min.y() + kGrazeMm, -kTall),
                           Vec3(route_box.max.x() - kGrazeMm, route_box.max.y() - kGrazeMm, kTall)};
  const Vec3 lo(route_box.min.x(), route_box.min.y(), 0), hi(route_box.max.x(), route_box.max.y(), 0);
  const std::array<Vec3, 6> pt{Vec3(e1.x(), e1.y(), 0), lo, Vec3(hi.x(), lo.y(), 0), hi, Vec3(lo.x(), hi.y(), 0),
                               Vec3(e2.x(), e2.y(), 0)};
  // A straight segment that misses the route box (over or beside it) needs no corner.
  const bool direct = !route_box.segment_hits(e1, e2);
  const NodeRoute r = direct ? NodeRoute{{0, 5, 0, 0, 0, 0}, 2} : shortest_route(pt, footprint);
  if (r.n < 2) return false;
  // Height by the distance travelled in plan view, from the exit's to the entry's.
  std::array<double, 6> along{};
  for (std::size_t k = 1; k < static_cast<std::size_t>(r.n); ++k)
    along[k] =
        along[k - 1] + (pt[static_cast<std::size_t>(r.node[k])] - pt[static_cast<std::size_t>(r.node[k - 1])]).norm();
  const double total = along[static_cast<std::size_t>(r.n - 1)];
  std::array<ToolPose, 6> planned{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(r.n); ++k) {
    const Vec3& q = pt[static_cast<std::size_t>(r.node[k])];
    const double f = total > 1e-9 ? along[k] / total : 0.0;
    const Vec3 p = k == 0                                   ? e1
                   : k + 1 == static_cast<std::size_t>(r.n) ? e2
                                                            : Vec3(q.x(), q.y(), e1.z() + f * (e2.z() - e1.z()));
    if ((k == 0 && p == retract) || (k + 1 == static_cast<std::size_t>(r.n) && p == approach)) continue;
    planned[n++] = via_pose(p, box);
  }
  const std::span<const ToolPose> route(planned.data(), n);
  // The grown box with the blends round every via; the route box with the vias on it.
  if (!transit_clear(retract, route, approach, box, zone_mm) || !transit_clear(retract, route, approach, route_box, 0))
    return false;
  if (via.capacity() - via.size() < n) return false;
  via.insert(via.end(), route.begin(), route.end());
  return true;
}

}  // namespace ovicut::plan
