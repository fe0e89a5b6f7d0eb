#include "algo/plan/planner.hpp"

#include <algorithm>
#include <cmath>

#include "algo/plan/landmarks.hpp"
#include "algo/plan/reachability.hpp"
#include "algo/plan/tool_frame.hpp"
#include "algo/plan/transit.hpp"

namespace ovicut::plan {
namespace {
constexpr std::size_t kMaxSlabPoints = 200000;
constexpr std::size_t kMaxNodes = 4096;
// the tip check's occupancy: 4 mm cells over a 1.2 x 1.2 x 2.4 m box (6.75 MB of bits,
// ~1 MB of them used on a carcass's box; coarser cells beyond)
constexpr std::size_t kMaxOccupancyCells = std::size_t{300} * 300 * 600;
constexpr std::size_t kCut2TangentHalfWindow = 5;
constexpr double kViaMarginMm = 10.0;
constexpr std::array<int, 6> kHorizontalIds{1, 3, 4, 5, 6, 7};
}  // namespace

Planner::Planner(const PlanParams& prm) : prm_(prm) {
  voxels_.reserve(prm.max_voxels);
  filtered_.reserve(prm.max_voxels);
  filter_.reserve(prm.max_voxels, static_cast<float>(2 * prm.voxel_mm));
  centre_.reserve(prm.max_voxels);
  tips_.reserve(EndFinder::kMaxCandidates);
  tip_view_.reserve(prm.max_scans, kMaxOccupancyCells);
  const std::size_t slab_cap = std::min(kMaxSlabPoints, prm.max_voxels);
  for (auto& s : slabs_) s.reserve(slab_cap);
  for (auto& s : sparse_slabs_) s.reserve(slab_cap);
  tracer_.reserve(slab_cap, kMaxNodes, prm.max_waypoints_per_cut);
  contour_.reserve(prm.max_waypoints_per_cut);
  cut2_.reserve(std::min(prm.max_voxels, std::size_t{400000}), prm.max_waypoints_per_cut * 4);
  for (int i = 0; i < kCutCount; ++i) {
    Cut& c = plan_.cuts[static_cast<std::size_t>(i)];
    c.id = i + 1;
    c.waypoints.reserve(prm.max_waypoints_per_cut);
    c.via.reserve(kMaxTransitVias);
  }
}

std::size_t Planner::prepare(const cloud::VoxelGrid& grid) {
  voxels_.clear();
  grid.centroids(voxels_);
  filter_.filter(voxels_.points(), prm_.outlier_k, filtered_);
  return filtered_.size();
}

std::size_t Planner::prepare(std::span<const cloud::Point> voxels) {
  voxels_.clear();
  for (const auto& p : voxels)
    if (!voxels_.push_back(p)) break;
  filter_.filter(voxels_.points(), prm_.outlier_k, filtered_);
  return filtered_.size();
}

void Planner::finish_cut(Cut& cut, std::size_t half_window) {
  // orientation, TCP, approach, retract for waypoints with p and outward set
  auto& wp = cut.waypoints;
  const std::size_t n = wp.size();
  const double min_chord = prm_.waypoint_spacing_mm;
  for (std::size_t i = 0; i < n; ++i) {
    Waypoint& w = wp[i];
    // The tangent is the chord between neighbours of the same part, widened
    // until it is at least one spacing long: the last step of a part is
    // often a millimetre or two (both ends are kept), and a tangent over it
    // would point anywhere.
    std::size_t lo = i, hi = i;
    auto widen = [&] {
      bool moved = false;
      if (lo > 0 && wp[lo - 1].part == w.part) --lo, moved = true;
      if (hi + 1 < n && wp[hi + 1].part == w.part) ++hi, moved = true;
      return moved;
    };
    for (std::size_t k = 0; k < half_window; ++k)
      if (!widen()) break;
    while ((wp[hi].p - wp[lo].p).norm() < min_chord)
      if (!widen()) break;
    const Vec3 t = wp[hi].p - wp[lo].p;
    const Mat3 R = tool_rotation(t, -w.outward, cut.plane_normal);
    w.q = to_quat(R);
    w.tcp = w.p + prm_.cut_depth_mm * R.col(2);
  }
  const Waypoint& f = wp.front();
  const Waypoint& l = wp.back();
  cut.approach = ToolPose{f.p + prm_.clearance_mm * f.outward, f.q, {}, false};
  cut.retract = ToolPose{l.p + prm_.clearance_mm * l.outward, l.q, {}, false};
}

Expected<void, PlanError> Planner::horizontal_cut(int id, double z, std::span<const cloud::Point> slab,
                                                  std::span<const cloud::Point> sparse, const Eigen::Vector2d& facing) {
  Cut& cut = plan_.cuts[static_cast<std::size_t>(id - 1)];
  if (static_cast<int>(slab.size()) < prm_.min_slab_points) {
    PlanError e =
        make_error(PlanErrorCode::SlabTooFewPoints, "cut %d: slab with too few points (%zu at z %.1f mm, need %d)", id,
                   slab.size(), z, prm_.min_slab_points);
    e.cut = id;
    return unexpected(e);
  }
  ContourParams cp;
  cp.z0 = z;
  cp.spacing_mm = prm_.waypoint_spacing_mm;
  cp.part_gap_mm = prm_.part_gap_mm;
  cp.node_mm = 2 * prm_.voxel_mm;
  cp.start_low_y = prm_.start_side == StartSide::LowY;
  cp.facing = facing;
  int parts = 0;
  const ContourStatus st = tracer_.trace(slab, cp, contour_, parts, sparse);
  if (st != ContourStatus::Ok) {
    PlanError e = st == ContourStatus::Full
                      ? make_error(PlanErrorCode::TooManyWaypoints, "cut %d: path needs more than %zu waypoints", id,
                                   prm_.max_waypoints_per_cut)
                      : make_error(PlanErrorCode::SlabTooFewPoints, "cut %d: slab at z %.1f mm holds no path", id, z);
    e.cut = id;
    return unexpected(e);
  }
  cut.waypoints.clear();
  cut.parts = parts;
  cut.plane_point = Vec3(plan_.landmarks.centre.x(), plan_.landmarks.centre.y(), z);
  cut.plane_normal = Vec3::UnitZ();
  for (const ContourPoint& c : contour_) {
    Waypoint w;
    w.p = c.p;
    w.outward = Vec3(-c.inward.x(), -c.inward.y(), 0);
    w.part = c.part;
    cut.waypoints.push_back(w);
  }
  finish_cut(cut, 1);
  return {};
}

Expected<const Plan*, PlanError> Planner::plan(std::size_t points_in) {
  plan_.points_in = points_in;
  plan_.points_used = filtered_.size();
  plan_.order = prm_.order;
  for (Cut& c : plan_.cuts) {
    c.waypoints.clear();
    c.via.clear();
    c.branch = -1;
  }
  const auto pts = filtered_.points();
  tip_view_.new_cloud();
  auto lm = find_landmarks(pts, prm_, TipCloud{voxels_.points(), filter_.kept()}, tips_, centre_, &tip_view_);
  if (!lm) return unexpected(lm.error());
  plan_.landmarks = *lm;
  Landmarks& L = plan_.landmarks;
  // bounding box
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  plan_.box_min = lo.cast<double>();
  plan_.box_max = hi.cast<double>();
  // slabs
  const std::array<double, 6> z = cut_heights(L, prm_);
  for (auto& s : slabs_) s.clear();
  const auto half = static_cast<float>(prm_.slab_mm);
  for (const auto& p : pts)
    for (std::size_t k = 0; k < 6; ++k)
      if (std::abs(p.z() - static_cast<float>(z[k])) <= half) slabs_[k].push_back(p);
  for (auto& s : sparse_slabs_) s.clear();
  {
    const auto vox = voxels_.points();
    const auto kept = filter_.kept();
    for (std::size_t i = 0; i < vox.size() && i < kept.size(); ++i)
      if (kept[i] == 0)
        for (std::size_t k = 0; k < 6; ++k)
          if (std::abs(vox[i].z() - static_cast<float>(z[k])) <= half) sparse_slabs_[k].push_back(vox[i]);
  }
  Eigen::Vector2d facing = prm_.scan_robot_base.head<2>() - L.centre;
  facing = facing.norm() > 0 ? Eigen::Vector2d(facing.normalized()) : Eigen::Vector2d::UnitX();
  for (std::size_t k = 0; k < 6; ++k) {
    auto r = horizontal_cut(kHorizontalIds[k], z[k], slabs_[k].points(), sparse_slabs_[k].points(), facing);
    if (!r) return unexpected(r.error());
  }
  // size envelope at cut 4: width (y-extent of the slab) and facing (mean outward normal)
  {
    float ymin = 1e30f, ymax = -1e30f;
    for (const auto& p : slabs_[2].points()) ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    L.body_width_cut4 = static_cast<double>(ymax - ymin);
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    const Cut& c4 = plan_.cuts[3];
    for (std::size_t i = 1; i < c4.waypoints.size(); ++i) {
      // weight by the segment length so the sampling does not bias the mean
      const double len = (c4.waypoints[i].p - c4.waypoints[i - 1].p).norm();
      if (c4.waypoints[i].part != c4.waypoints[i - 1].part) continue;
      m += len * (c4.waypoints[i].outward + c4.waypoints[i - 1].outward).head<2>();
    }
    L.facing_deg = m.norm() > 0 ? rad2deg(std::acos(std::clamp(m.normalized().dot(facing), -1.0, 1.0))) : 180.0;
    if (L.body_width_cut4 < prm_.width_min_mm || L.body_width_cut4 > prm_.width_max_mm) {
      PlanError e = make_error(PlanErrorCode::WidthOutOfRange,
                               "body width out of range: %.0f mm at cut 4 (z %.0f mm), allowed %.0f..%.0f mm",
                               L.body_width_cut4, z[2], prm_.width_min_mm, prm_.width_max_mm);
      e.cut = 4;
      return unexpected(e);
    }
    if (L.facing_deg > prm_.facing_max_deg)
      return unexpected(make_error(PlanErrorCode::FacingOutOfRange,
                                   "facing out of range: the back faces %.1f deg away from the scanning robot, "
                                   "allowed %.1f deg",
                                   L.facing_deg, prm_.facing_max_deg));
  }
  // cut 2: from c (first waypoint of cut 5) to a (first waypoint of cut 1)
  {
    Cut& c2 = plan_.cuts[1];
    const Vec3 c = plan_.cuts[4].waypoints.front().p, a = plan_.cuts[0].waypoints.front().p;
    if (!cut2_.build(pts, c, a, L.centre, prm_.waypoint_spacing_mm, 4 * prm_.clearance_mm, c2)) {
      PlanError e =
          make_error(PlanErrorCode::Degenerate, "cut 2: no surface between c and a (%.0f mm apart)", (a - c).norm());
      e.cut = 2;
      return unexpected(e);
    }
    // The straight line c-a crosses the opened belly and the foreleg roots, so
    // the nearest surface points there have normals that swing about; the
    // blade would have to follow them. Each waypoint's outward normal is kept
    // within 45 deg of the normal interpolated between the known-good ends
    // (cut 5's and cut 1's first waypoints) and smoothed, so the tool turns
    // gradually along the cut.
    {
      const Vec3 nc = plan_.cuts[4].waypoints.front().outward, na = plan_.cuts[0].waypoints.front().outward;
      auto& w = c2.waypoints;
      const std::size_t n = w.size();
      for (std::size_t i = 0; i < n; ++i) {
        const double f = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
        Vec3 ref = (1.0 - f) * nc + f * na;
        if (ref.norm() < 1e-9) ref = nc;
        ref.normalize();
        if (w[i].outward.dot(ref) < std::cos(deg2rad(45.0))) w[i].outward = ref;
      }
      for (int pass = 0; pass < 2; ++pass) {
        Vec3 prev = w.empty() ? Vec3::Zero() : w[0].outward;
        for (std::size_t i = 1; i + 1 < n; ++i) {
          const Vec3 cur = w[i].outward;
          Vec3 m = prev + cur + w[i + 1].outward;
          if (m.norm() > 1e-9) w[i].outward = m.normalized();
          prev = cur;
        }
      }
    }
    // The tangent over +-50 mm: the nearest-surface points zigzag where the
    // line crosses the foreleg roots, and a tangent from the neighbours
    // alone would swing the blade by tens of degrees between waypoints.
    finish_cut(c2, kCut2TangentHalfWindow);
  }
  // transit between consecutive cuts in execution order
  GrownBox box{plan_.box_min - Vec3::Constant(prm_.clearance_mm), plan_.box_max + Vec3::Constant(prm_.clearance_mm)};
  // Via-points point z_U at the box's axis; the via stands off the grown box
  // by the cutter's length as well, so a flange on the carcass side of the
  // TCP (a blade that reaches through, docs/tool-frame.md) stays outside too.
  // It is never smaller than the vias' blend zone, so a blend stays outside too.
  const double via_margin = std::max(kViaMarginMm + prm_.tool.t.norm(), static_cast<double>(kTransitViaZoneMm));
  for (std::size_t k = 1; k < prm_.order.size(); ++k) {
    const Cut& prev = plan_.cuts[static_cast<std::size_t>(prm_.order[k - 1] - 1)];
    Cut& next = plan_.cuts[static_cast<std::size_t>(prm_.order[k] - 1)];
    if (!plan_transit(prev.retract.p, prev.waypoints.back().outward, next.approach.p, next.waypoints.front().outward,
                      box, via_margin, kTransitViaZoneMm, next.via)) {
      PlanError e = make_error(PlanErrorCode::Degenerate, "cut %d: no transit from cut %d clear of the grown box",
                               next.id, prev.id);
      e.cut = next.id;
      return unexpected(e);
    }
  }
  // reachability in execution order, one branch per cut
  if (prm_.check_reach) {
    Joints seed = prm_.seed;
    for (int id : prm_.order) {
      Cut& c = plan_.cuts[static_cast<std::size_t>(id - 1)];
      auto t = check_transit(c, prm_, seed);
      if (!t) return unexpected(t.error());
      auto r = check_reach(c, prm_, seed);
      if (!r) return unexpected(r.error());
    }
  }
  return &plan_;
}

}  // namespace ovicut::plan
