#include "algo/plan/reachability.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "algo/plan/tool_frame.hpp"

namespace ovicut::plan {
namespace {

Pose flange_of(const Vec3& tcp, const Quat& q, const Pose& tool) {
  return flange_target(Pose{q.toRotationMatrix(), tcp}, tool);
}

double joint_dist(const Joints& a, const Joints& b) {
  double s = 0;
  for (std::size_t i = 0; i < 6; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

}  // namespace

Expected<void, PlanError> check_reach(Cut& cut, const PlanParams& prm, Joints& seed) {
  const std::size_t n = cut.waypoints.size();
  // Poses in execution order: approach, waypoints..., retract (index -1 and n).
  auto pose_at = [&](long i) {
    if (i < 0) return flange_of(cut.approach.p, cut.approach.q, prm.tool);
    if (static_cast<std::size_t>(i) >= n) return flange_of(cut.retract.p, cut.retract.q, prm.tool);
    const Waypoint& w = cut.waypoints[static_cast<std::size_t>(i)];
    return flange_of(w.tcp, w.q, prm.tool);
  };
  // Branch order: by distance of the approach's solution from the seed.
  std::array<std::pair<double, int>, kin::kBranchCount> order{};
  for (int b = 0; b < kin::kBranchCount; ++b) {
    const auto q = kin::inverse_branch(prm.opw, prm.limits, pose_at(-1), b, seed);
    order[static_cast<std::size_t>(b)] = {q ? joint_dist(*q, seed) : 1e300 + b, b};
  }
  std::sort(order.begin(), order.end());
  long best_reached = -2;
  int best_branch = -1;
  for (const auto& [d, b] : order) {
    Joints prev = seed;
    long i = -1;
    for (; i <= static_cast<long>(n); ++i) {
      const auto q = kin::inverse_branch(prm.opw, prm.limits, pose_at(i), b, prev);
      if (!q) break;
      prev = *q;
      if (i < 0)
        cut.approach.joints = *q, cut.approach.checked = true;
      else if (static_cast<std::size_t>(i) >= n)
        cut.retract.joints = *q, cut.retract.checked = true;
      else
        cut.waypoints[static_cast<std::size_t>(i)].joints = *q;
    }
    if (i > static_cast<long>(n)) {
      cut.branch = b;
      seed = prev;
      return {};
    }
    if (i - 1 > best_reached) best_reached = i - 1, best_branch = b;
  }
  const long fail = best_reached + 1;
  PlanError e;
  if (fail < 0) {
    e = make_error(PlanErrorCode::Unreachable, "cut %d: approach unreachable (TCP %.1f %.1f %.1f mm)", cut.id,
                   cut.approach.p.x(), cut.approach.p.y(), cut.approach.p.z());
    e.waypoint = -2;
  } else if (static_cast<std::size_t>(fail) >= n) {
    e = make_error(PlanErrorCode::Unreachable, "cut %d: retract unreachable in IK branch %d held along the cut", cut.id,
                   best_branch);
    e.waypoint = -3;
  } else {
    const Vec3& p = cut.waypoints[static_cast<std::size_t>(fail)].tcp;
    e = make_error(PlanErrorCode::Unreachable,
                   "cut %d: waypoint %ld unreachable (TCP %.1f %.1f %.1f mm) in IK branch %d held along the cut",
                   cut.id, fail, p.x(), p.y(), p.z(), best_branch);
    e.waypoint = static_cast<int>(fail);
  }
  e.cut = cut.id;
  return unexpected(e);
}

Expected<void, PlanError> check_transit(Cut& cut, const PlanParams& prm, Joints& seed) {
  for (std::size_t i = 0; i < cut.via.size(); ++i) {
    ToolPose& v = cut.via[i];
    const auto pick = kin::inverse_nearest(prm.opw, prm.limits, flange_of(v.p, v.q, prm.tool), seed);
    if (!pick) {
      PlanError e =
          make_error(PlanErrorCode::Unreachable, "cut %d: transit via-point %zu unreachable (TCP %.1f %.1f %.1f mm)",
                     cut.id, i, v.p.x(), v.p.y(), v.p.z());
      e.cut = cut.id;
      e.waypoint = -4;
      return unexpected(e);
    }
    v.joints = pick->q;
    v.checked = true;
    seed = pick->q;
  }
  return {};
}

}  // namespace ovicut::plan
