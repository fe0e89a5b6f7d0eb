#pragma once
// The cut plan (spec cutting-scheme.md, interfaces.md "plan.json"): the
// landmarks and the seven cuts, each a list of tool poses of the cutter {U}
// in {O2}, mm. Capacity is fixed when the Planner is made
// (7 cuts x max_waypoints_per_cut); nothing grows while planning.
#include <array>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "algo/base/pose.hpp"
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::plan {

inline constexpr int kCutCount = 7;

// How well the cloud supports one landmark (plan.json landmarks.support):
// the points its estimate rests on and their spread (mm; for the centre line
// the horizontal radius of gyration, for heights the standard deviation of
// the supporting points' z).
struct LandmarkSupport {
  std::size_t points = 0;
  double spread_mm = 0;
};

// How completely a foreleg tip's band is seen (band_support.hpp): its
// centroid's height minus the height of the centre of the round end fitted
// to it (the centroid's shift by what is not seen), and that end's radius.
struct TipBandSupport {
  double centroid_shift_z_mm = 0;
  double end_radius_mm = 0;
  // a lopsided band checked against the scan poses (tip_visibility.hpp):
  // its missing area that a scan pose sees, that part's move of the
  // centroid in height, and the round end's missing-but-seen area beyond
  // the largest distance (0 when not checked)
  double missing_seen_mm2 = 0;
  double hole_shift_z_mm = 0;
  double beyond_seen_mm2 = 0;  // the round end beyond the largest distance, missing but seen
};

struct Landmarks {
  double z_neck = 0, z_foreleg = 0, z_hindleg = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();             // centre line (x, y) in {O2}
  std::array<Vec3, 2> foreleg_tip{Vec3::Zero(), Vec3::Zero()};  // [0] low-y side, [1] high-y side
  double body_width_cut4 = 0;                                   // y-extent of the slab at cut 4, mm
  double facing_deg = 0;        // angle between the back's mean outward normal and the direction to the scanning robot
  double z_min = 0, z_max = 0;  // extent of the filtered cloud
  // [0] centre line, [1] z_neck, [2] foreleg tip low-y, [3] foreleg tip high-y, [4] z_hindleg
  std::array<LandmarkSupport, 5> support{};
  std::array<TipBandSupport, 2> tip_band{};  // [0] low-y, [1] high-y
};

// One tool pose on a path. p is on the carcass surface (plan.json "p"); the
// TCP target is tcp = p + cut_depth * z_U. q is the orientation of {U}
// (quaternion scalar first in files). outward is the outward surface normal.
struct Waypoint {
  Vec3 p = Vec3::Zero();
  Vec3 tcp = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 outward = Vec3::Zero();
  Joints joints{};  // IK solution of the flange target W U^-1 (rad)
  int part = 0;     // which separate part of the slab (0, 1, ...)
};

// A pose off the path (approach, retract, via): TCP position and orientation.
struct ToolPose {
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
  Joints joints{};
  bool checked = false;  // joints hold a reachable IK solution
};

struct Cut {
  int id = 0;
  Vec3 plane_point = Vec3::Zero();
  Vec3 plane_normal = Vec3::UnitZ();
  ToolPose approach, retract;
  std::vector<Waypoint> waypoints;  // reserved: max_waypoints_per_cut
  std::vector<ToolPose> via;        // transit from the previous cut's retract to this approach (outside the grown box)
  int branch = -1;                  // IK branch held along the cut (opw.hpp)
  int parts = 1;                    // separate parts covered in turn
};

struct Plan {
  Landmarks landmarks;
  std::array<Cut, kCutCount> cuts;  // cuts[i].id == i + 1
  std::array<int, kCutCount> order{1, 2, 3, 4, 5, 6, 7};
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();  // cloud bounding box (not grown)
  std::size_t points_in = 0, points_used = 0;
};

enum class PlanErrorCode {
  EmptyCloud,
  HeightOutOfRange,
  WidthOutOfRange,
  FacingOutOfRange,
  LandmarksOutOfOrder,
  MissingForeleg,
  LandmarkUnsupported,
  SlabTooFewPoints,
  TooManyWaypoints,
  Degenerate,
  Unreachable,
};

const char* to_string(PlanErrorCode c);

// An error value: a code and one readable line (fixed size, no allocation).
struct PlanError {
  PlanErrorCode code = PlanErrorCode::EmptyCloud;
  std::array<char, 192> message{};
  int cut = 0;        // 1..7 when the error is about a cut
  int waypoint = -1;  // index when about a waypoint; -2 approach, -3 retract, -4 transit via-point
};

template <typename... Args>
PlanError make_error(PlanErrorCode c, const char* fmt, Args... args) {
  PlanError e;
  e.code = c;
  std::snprintf(e.message.data(), e.message.size(), fmt, args...);
  return e;
}

}  // namespace ovicut::plan
