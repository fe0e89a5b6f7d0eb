#pragma once
// The moves between cuts (cutting-scheme.md "Waypoints"): from the retract
// of one cut to the approach of the next, the TCP and the flange stay outside
// the carcass cloud's bounding box grown by clearance_mm.
//
// Route: from the retract, straight out along its outward normal to the
// grown box's surface (exit point); the same backwards for the approach
// (entry point). If the straight segment exit -> entry misses the box, those
// two points are the via-points; otherwise the route walks around the box's
// footprint (x-y) the shorter way via its corners (pushed out by a margin) at
// the exit's height, then moves vertically, outside the footprint, to the
// entry's height. Via orientations point z_U horizontally at the box's
// vertical axis (y_U down), so the flange, behind the TCP along -z_U, is
// farther out still (the box is convex and contains its axis).
#include <vector>

#include "algo/base/pose.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::plan {

struct GrownBox {
  Vec3 min, max;
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() > min.array()).all() && (p.array() < max.array()).all();
  }
  // Does the segment a-b pass through the open box?
  [[nodiscard]] bool segment_hits(const Vec3& a, const Vec3& b) const;
};

// The most via-points one transit plans (the planner reserves this many).
inline constexpr std::size_t kMaxTransitVias = 8;

// Appends the via-points (at most kMaxTransitVias) to `via` (must have room).
void plan_transit(const Vec3& retract, const Vec3& retract_out, const Vec3& approach, const Vec3& approach_out,
                  const GrownBox& box, double margin_mm, std::vector<ToolPose>& via);

}  // namespace ovicut::plan
