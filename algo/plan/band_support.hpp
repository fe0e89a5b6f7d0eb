#pragma once
// Is a foreleg tip's band seen whole? The tip is the area centroid of the
// band: the surface within band_mm of the foreleg's largest distance from
// the centre line (cutting-scheme.md, "Landmarks"). A scanner hole over part
// of the band moves that centroid away from the hole, and the point count
// does not show it (a band half hidden still holds ~50 points).
//
// On a rounded end of radius R (the spec's rounded end; 20-25 mm in the
// simulated families) the band is a spherical cap of height h = band_mm
// around the horizontal direction away from the centre line, of radius
// a = sqrt(2 R h - h^2) ~ 14 mm across. The distance from the (vertical)
// centre line does not change under the mirror z -> 2 z_c - z about the
// end's centre height z_c, so a whole band is mirror-symmetric about that
// plane and its centroid lies at z_c. The end's centre does not need the
// band to be whole: it is the centre of the sphere fitted to the band's
// points (algebraic least squares, each point weighted by its area), fixed
// by the curvature of the part that is seen. So
//   centroid_shift_z = z(centroid) - z_c
// estimates how far what is not seen moved the centroid in height: 0 on a
// whole band, 4 a / (3 pi) ~ 6 mm with the band's lower half gone (the
// centroid of a half disc; the cap's area is uniform in depth). Where the
// end is not round the shift is not zero either, and rightly refused: the
// check cannot vouch for such a tip. A part of the band that no scan pose
// sees (so not in the spec's truth either) looks the same as one a hole
// hid; with the scan poses given, tip_visibility.hpp tells them apart
// (without, both are refused; docs/planning.md).
#include <span>

#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::plan {

struct BandShape {
  bool fitted = false;  // false: the band fits no sphere (too few points, flat)
  Vec3 end_centre = Vec3::Zero();
  double end_radius = 0;
  double centroid_shift_z = 0;
};

// pts: the candidates; area[i] > 0 for the band's points (their area), 0
// for the rest; centroid: the band's area centroid.
BandShape band_shape(std::span<const cloud::Point> pts, std::span<const double> area, const Vec3& centroid);

}  // namespace ovicut::plan
