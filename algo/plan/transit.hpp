#pragma once
// The moves between cuts (cutting-scheme.md "Waypoints"): from the retract
// of one cut to the approach of the next, the TCP and the flange stay outside
// the carcass cloud's bounding box grown by clearance_mm.
//
// Route: the transit keeps out of the route box, the grown box widened in x
// and y by a margin (the planner's: the cutter's length and a little more,
// so a flange anywhere within the cutter's length of the TCP is outside the
// grown box too). From the retract, straight out along its horizontal
// outward normal until it leaves the route box (exit point); the same
// backwards for the approach (entry point). Then the shortest way between
// the two in plan view round the route box's footprint: a visibility graph
// over the exit, the entry and the footprint's four corners, an edge only
// where its segment misses the footprint. Height changes linearly with the
// distance travelled (a diagonal instead of a level walk and a vertical
// leg): a segment whose plan view misses the footprint misses the box at
// any height. Every segment is checked against both boxes before the route
// is used. Via orientations point z_U horizontally at the box's vertical
// axis (y_U down), so the flange, behind the TCP along -z_U, is farther out.
#include <span>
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

// The zone the robot blends transit via-points with (RAPID zonedata z100,
// the simulator's transit corners). A controller leaves the programmed
// corner only inside this sphere round the via, so every via keeps at least
// this far from the grown box (transit_clear) and the planner's margin is
// never smaller. The approach and the retract stay at kTransitEndZoneMm:
// they lie clearance_mm off the surface, where a wide blend would cut in.
inline constexpr int kTransitViaZoneMm = 100;
inline constexpr int kTransitEndZoneMm = 10;

// Does the polyline retract, via..., approach keep out of `box` on every
// segment, and every via at least zone_mm from it (its blend)? The first
// and last segments are exempt where their end lies inside the box (the
// retract and approach are clearance_mm off the surface, inside the grown
// box by construction, and leave it along their normals).
[[nodiscard]] bool transit_clear(const Vec3& retract, std::span<const ToolPose> via, const Vec3& approach,
                                 const GrownBox& box, double zone_mm);

// Appends the via-points (at most kMaxTransitVias) to `via` (must have room),
// each blended with zone_mm (at most margin_mm).
// Returns false (and appends nothing) if no route clear of the boxes was
// found, which the construction rules out; the planner refuses the plan.
[[nodiscard]] bool plan_transit(const Vec3& retract, const Vec3& retract_out, const Vec3& approach,
                                const Vec3& approach_out, const GrownBox& box, double margin_mm, double zone_mm,
                                std::vector<ToolPose>& via);

}  // namespace ovicut::plan
