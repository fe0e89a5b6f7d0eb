#pragma once
// Is the part of a foreleg tip's band that the cloud lacks a hole in the
// scans, or surface that no scan pose sees? The truth is defined on the
// visible surface (cutting-scheme.md), so a part no pose sees is not in it
// either and the band's lean is the truth's: the tip stands. A part that a
// pose would have seen is in the truth and not in the cloud: the tip is off
// by what that part would add, and is refused when that is too much.
//
// Two places are asked, each on the sphere fitted to the band (its centre m,
// radius R; band_support.hpp):
// - the band's mirror: each band point mirrored about m's height (as far
//   from the centre line, so in the band of a whole end) with no point of
//   the cloud near the end within kMissMm is missing; a missing one that a
//   pose sees adds its area there. shift_z: how far that would move the
//   centroid in height, (sum a (z' - z_tip)) / (band + missing-seen area),
//   on end_finder's areas.
// - beyond the largest distance: where the sphere reaches farther than the
//   band's largest distance (its far cap from d_max + kBeyondMm on, sampled
//   evenly by area: a cap's area is uniform in depth), a sample missing from
//   the cloud that a pose sees is surface a hole hid: the true extreme, and
//   with it the band, lies there, not where the cloud puts it.
// A pose sees a point when it lies within the scanner's range along the ray
// and its field of view, faces the scanner (the sphere's normal within
// max_incidence of the direction to it), and the ray meets no occupied cell
// of the filtered cloud (cells of kCellMm, coarser when the cloud's box
// does not fit the reserved cells). Within kEndSkipMm of the sphere the ray
// is not tested: a convex end hides none of its own points that face the
// scanner, and the band's points beside the sample are no occluders.
// Measured per seed, and the thresholds: docs/planning.md.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/plan_params.hpp"

namespace ovicut::plan {

struct BandHole {
  double band_mm2 = 0;          // the band's area
  double missing_mm2 = 0;       // its mirror's area with no point near it
  double missing_seen_mm2 = 0;  // of that, what some scan pose sees
  double shift_z = 0;           // the centroid's move in height by the missing-but-seen part
  // the fitted sphere beyond the largest distance: missing, and of that seen by a pose
  double beyond_missing_mm2 = 0, beyond_seen_mm2 = 0;
};

// The fitted end and its band (band_support.hpp, end_finder.hpp).
struct BandOnEnd {
  Eigen::Vector2d centre_line = Eigen::Vector2d::Zero();
  double d_max = 0;  // the largest distance from the centre line
  double band_mm = 0;
  Vec3 tip = Vec3::Zero();  // the band's centroid
  Vec3 end_centre = Vec3::Zero();
  double end_radius = 0;
};

class TipVisibility {
 public:
  void reserve(std::size_t max_scans, std::size_t max_cells);
  // The scanner pose ({S} in {O2}) of each scan of the cloud; false (and no
  // pose kept) when there are more than reserved.
  bool set_scanners(std::span<const Pose> scanners);
  [[nodiscard]] bool has_scanners() const { return !scanners_.empty(); }
  // A new cloud: the occupancy is built again on the next band_hole.
  void new_cloud() { built_ = false; }
  // occluders: the filtered cloud; near: the points near the end (the
  // candidates) and which of them count (good[i] != 0).
  BandHole band_hole(std::span<const cloud::Point> occluders, std::span<const cloud::Point> near,
                     std::span<const std::uint8_t> good, std::span<const double> area, const BandOnEnd& band,
                     const ScanView& view);

 private:
  void build(std::span<const cloud::Point> pts);
  [[nodiscard]] bool occupied(const Vec3& p) const;
  [[nodiscard]] bool seen(const Vec3& q, const Vec3& normal, const Vec3& end_centre, double end_radius,
                          const ScanView& view) const;

  std::vector<Pose> scanners_;
  std::vector<std::uint64_t> bits_;
  std::size_t max_cells_ = 0;
  bool built_ = false;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
  double cell_ = 0;
  std::array<std::int64_t, 3> dim_{};
};

}  // namespace ovicut::plan
