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

constexpr double kTwoPi = 2.0 * kPi;
// A larger step between neighbouring poses of one cut is a flip, not a move.
constexpr double kMaxJointStepRad = deg2rad(90.0);

// The branch's solution with each axis at the whole-turn equivalent nearest
// prev, whatever the limits: along a cut the joints move continuously, so an
// axis that would have to jump a turn to stay inside its limits has run out of
// range. At the start of a new part of the slab (the second hind leg) the
// cutter turns round across the gap: a long step, not a flip, and axes 4 and 6
// take the in-limit turn nearest the middle of their ranges, so the wrist has
// room to wind round the next part as it did round the last.
std::optional<Joints> follow(const OpwParameters& opw, const JointLimits& lim, const Pose& flange, int branch,
                             const Joints& prev, bool new_part) {
  const kin::IkSolutions all = kin::inverse(opw, flange);
  const auto b = static_cast<std::size_t>(branch);
  if (!all.valid[b]) return std::nullopt;
  Joints q = all.q[b];
  double step = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    q[i] += kTwoPi * std::round((prev[i] - q[i]) / kTwoPi);
    step = std::max(step, std::abs(q[i] - prev[i]));
  }
  if (!new_part) {
    if (!lim.contains(q) || step > kMaxJointStepRad) return std::nullopt;
    return q;
  }
  std::optional<Joints> best;
  double best_off = 0;
  for (int k4 = -1; k4 <= 1; ++k4) {
    for (int k6 = -1; k6 <= 1; ++k6) {
      Joints v = q;
      v[3] += k4 * kTwoPi;
      v[5] += k6 * kTwoPi;
      if (!lim.contains(v)) continue;
      const double off =
          std::abs(v[3] - 0.5 * (lim.min[3] + lim.max[3])) + std::abs(v[5] - 0.5 * (lim.min[5] + lim.max[5]));
      if (!best || off < best_off) best = v, best_off = off;
    }
  }
  return best;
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
  // Starts: every branch, with axes 4 and 6 (whose ranges exceed a turn)
  // started on each in-limit turn, nearest the seed first. A wrist that winds
  // along the cut (around a hind leg, say) needs the turn that leaves it room.
  struct Start {
    double d;
    int branch;
    Joints q;
  };
  std::array<Start, kin::kBranchCount * 9> starts{};
  std::size_t ns = 0;
  const kin::IkSolutions first = kin::inverse(prm.opw, pose_at(-1));
  for (int b = 0; b < kin::kBranchCount; ++b) {
    const auto bi = static_cast<std::size_t>(b);
    if (!first.valid[bi]) continue;
    Joints base = first.q[bi];
    for (std::size_t i = 0; i < 6; ++i) base[i] += kTwoPi * std::round((seed[i] - base[i]) / kTwoPi);
    for (int k4 = -1; k4 <= 1; ++k4) {
      for (int k6 = -1; k6 <= 1; ++k6) {
        Joints q = base;
        q[3] += k4 * kTwoPi;
        q[5] += k6 * kTwoPi;
        if (prm.limits.contains(q)) starts[ns++] = Start{joint_dist(q, seed), b, q};
      }
    }
  }
  std::sort(starts.begin(), starts.begin() + static_cast<long>(ns),
            [](const Start& x, const Start& y) { return x.d < y.d || (x.d == y.d && x.branch < y.branch); });
  long best_reached = ns > 0 ? -1 : -2;
  int best_branch = -1;
  for (std::size_t k = 0; k < ns; ++k) {
    const int b = starts[k].branch;
    Joints prev = starts[k].q;
    cut.approach.joints = prev;
    cut.approach.checked = true;
    long i = 0;
    for (; i <= static_cast<long>(n); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const bool new_part = iu > 0 && iu < n && cut.waypoints[iu].part != cut.waypoints[iu - 1].part;
      const auto q = follow(prm.opw, prm.limits, pose_at(i), b, prev, new_part);
      if (!q) break;
      prev = *q;
      if (static_cast<std::size_t>(i) >= n)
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
  cut.approach.checked = false;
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
