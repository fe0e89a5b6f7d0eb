#pragma once
// Cut 2 (cutting-scheme.md): on the surface from c (first waypoint of cut 5)
// to a (first waypoint of cut 1). The straight line c -> a is sampled every
// spacing_mm, each sample moved to the nearest point of the carcass cloud
// (over the band of points within band_mm of the segment, indexed by
// cloud::PointBuckets), the
// ends kept exactly at c and a, and the polyline resampled by arc length.
// Its plane is the least-squares plane through the waypoints; when they are
// (nearly) collinear that plane is not defined and the plane through c -> a
// containing the mean surface normal is used instead (the plane the least-
// squares fit tends to as the surface bulge vanishes).
// Outward normals come from 16-neighbour PCA on the band, pointing away from
// the centre line.
#include <cstddef>
#include <span>
#include <vector>

#include "algo/cloud/point_buckets.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::plan {

class SurfacePath {
 public:
  void reserve(std::size_t max_band, std::size_t max_out);
  // Fills cut.waypoints (p, outward), cut.plane_point/normal. False if the
  // band is empty or the path needs more than the waypoint capacity.
  bool build(std::span<const cloud::Point> cloud, const Vec3& c, const Vec3& a, const Eigen::Vector2d& centre,
             double spacing_mm, double band_mm, Cut& cut);

 private:
  cloud::PointCloud band_;
  cloud::PointBuckets index_;
  std::vector<Vec3> line_, path_;
};

}  // namespace ovicut::plan
