#pragma once
// Everything the planner needs from the cell configuration. The [cutting]
// section is the base (config::CuttingConfig is plan::CuttingParams); the
// rest the app fills from config::CellConfig (algo knows no configuration).
// Millimetres and radians.
#include <array>
#include <cstddef>

#include "algo/base/pose.hpp"
#include "algo/plan/cutting_params.hpp"
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::plan {

// What one scan pose sees (tip_visibility.hpp): the scanner's range along a
// ray and its field of view (config [scanner]), and the largest incidence
// at which a surface still returns points (a structured-light scanner's
// limit; the simulated scanner's too).
struct ScanView {
  double range_min_mm = 400, range_max_mm = 900;
  double fov_h_deg = 60, fov_v_deg = 45;
  double max_incidence_deg = 80;
};

// The configuration's [cutting] section (cutting_params.hpp), plus what the
// planner takes from the rest of the cell and its own constants.
struct PlanParams : CuttingParams {
  // A foreleg tip is the centroid of the points within tip_band_mm of the
  // foreleg's largest distance from the centre line (cutting-scheme.md).
  double tip_band_mm = 5.0;
  // Support below which a landmark is refused (landmarks.support): points
  // in a foreleg's tip band, points within 1 mm of the neck's end.
  int min_tip_points = 12;
  int min_neck_points = 4;
  // A foreleg tip is refused when its band's centroid lies more than this
  // above or below the centre of the round end fitted to the band
  // (band_support.hpp: the centroid's shift by a part of the band that is
  // not seen). z_foreleg is the mean of the two tips, so a tip shifted by
  // 2 mm moves it by 1 mm, the landmark goal, on its own: a plan with a
  // larger shift cannot be trusted to the goal (docs/planning.md,
  // "Accuracy against the spec's truth": derivation and refusal rate).
  double max_tip_centroid_shift_mm = 2.0;
  // With the scan poses given (Planner::set_scanners), such a tip is refused
  // only when the part of its band that is missing but that a scan pose
  // sees (a hole) would move its centroid by more than this
  // (tip_visibility.hpp); a part no pose sees is not in the truth either.
  // Half the shift's threshold: the estimate falls short of the error (the
  // mirror finds only part of what a hole hid; docs/planning.md).
  double max_tip_hole_shift_mm = 1.0;
  // and when the round end fitted to the band reaches beyond the largest
  // distance over more than this area that is missing but a pose sees: a
  // hole there hides the true extreme, and the band is elsewhere
  double max_tip_beyond_seen_mm2 = 150.0;
  ScanView scan_view;
  // capacities
  std::size_t max_points = 300000 * 32;  // points read (merged)
  std::size_t max_waypoints_per_cut = 400;
  std::size_t max_scans = 32;  // scanner poses kept for the tip check
  // the cell
  Vec3 scan_robot_base = Vec3(2700, 0, 0);  // {O1} origin in {O2}: the back faces it
  Pose tool;                                // {U} in {E2}
  OpwParameters opw;                        // cutting robot
  JointLimits limits;
  Joints seed{};            // IK seed for the first cut (the park position)
  bool check_reach = true;  // false only in tests of geometry alone
};

}  // namespace ovicut::plan
