#pragma once
// The landmarks of cutting-scheme.md on the merged, outlier-filtered cloud:
// - centre line: vertical line through the area-weighted centroid (x, y) of
//   the surface in the middle third of the cloud's height (centre_line.hpp:
//   each horizontal slice's contour weighted by its length);
// - z_neck: height of the lowest point within centre_radius_mm (horizontal)
//   of the centre line;
// - foreleg tips: in the lower half between z_neck and z_hindleg, on each side
//   of the centre line across y, the area-weighted centroid of the points
//   within tip_band_mm (5) of the largest horizontal distance from the centre
//   line (end_finder.hpp: on the voxels with the filter's sparse far ends put
//   back, each point's area from the local density); the filtered cloud's
//   largest distance (the 4th farthest point, so a lone speck does not set
//   it) must reach foreleg_min_reach_mm beyond the body's widest point in the
//   middle third, else that foreleg is missing;
// - z_foreleg: mean height of the two tips; z_hindleg: the highest point.
// Refused (error value): empty cloud, a missing foreleg, landmarks out of
// order (z_neck < z_foreleg < z_hindleg), height outside the envelope, a
// landmark not supported (Landmarks::support: too few points for a tip or
// the neck; a tip whose band is not seen whole: check_tip_band).
// The width and facing checks need cut 4's path and are done by the planner.
#include <span>

#include "algo/base/expected.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/centre_line.hpp"
#include "algo/plan/end_finder.hpp"
#include "algo/plan/plan_params.hpp"
#include "algo/plan/plan_types.hpp"
#include "algo/plan/tip_visibility.hpp"

namespace ovicut::plan {

// tip_cloud: the voxels before the filter and its verdict (end_finder.hpp);
// tips, centre: the finders' reserved memory (centre: for tip_cloud.voxels);
// view: the scan poses for the tip check (nullptr or none set: a lopsided
// band is refused whatever the poses see).
Expected<Landmarks, PlanError> find_landmarks(std::span<const cloud::Point> cloud, const PlanParams& prm,
                                              const TipCloud& tip_cloud, EndFinder& tips, CentreLine& centre,
                                              TipVisibility* view = nullptr);
// The same on the filtered cloud alone (nothing to put back).
Expected<Landmarks, PlanError> find_landmarks(std::span<const cloud::Point> cloud, const PlanParams& prm);

// A foreleg tip (side 0: low-y, 1: high-y) is refused when its band is not
// seen whole (band_support.hpp): its centroid more than
// max_tip_centroid_shift_mm above or below the centre of the round end
// fitted to it, or no round end fits. A lopsided band checked against the
// scan poses (tip.hole_checked, tip_visibility.hpp) is refused only when
// its missing part that a pose sees would move the centroid by more than
// max_tip_hole_shift_mm: a hole; missing where no pose sees, it stands.
// A lopsided band (shift beyond max_tip_centroid_shift_mm) against the
// scan poses in view: fills tip.hole_checked and what it found
// (tip_visibility.hpp); tips: the finder of this tip (its candidates).
// Nothing when view has no poses or the band is not lopsided.
void check_band_against_scans(TipVisibility& view, std::span<const cloud::Point> cloud, const EndFinder& tips,
                              const Eigen::Vector2d& centre, const PlanParams& prm, TipEstimate& tip);

Expected<void, PlanError> check_tip_band(const TipEstimate& tip, std::size_t side, const PlanParams& prm);

// The heights of cuts 1, 3, 4, 5, 6, 7 (in that order) from the landmarks.
std::array<double, 6> cut_heights(const Landmarks& lm, const PlanParams& prm);

}  // namespace ovicut::plan
