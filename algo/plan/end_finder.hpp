#pragma once
// The carcass's ends by cutting-scheme.md's definitions where the scans see
// them sparsely: the foreleg tips, and the extreme heights (z_neck: the
// lowest point near the centre line; z_hindleg: the highest point), each
// on the voxels with the density filter's removed far ends put back.
//
// One foreleg tip by cutting-scheme.md's definition: the area-weighted
// centroid of that foreleg's surface points whose horizontal distance from
// the centre line is within band_mm of the foreleg's largest distance.
//
// Two things make the plain estimate on the filtered voxel cloud miss the
// defined quantity by 1-3 mm on a tip seen sparsely (measured,
// docs/planning.md):
// - the density filter removes real surface where the scans see it only at
//   grazing angles: the far end of a tip, and with it the largest distance
//   (up to 1.7 mm) and so the whole band. Here a voxel the filter removed
//   is put back when at least kRestoreNeighbours kept (or put back) voxels
//   lie within kRestoreRadiusMm of it (up to 8 passes, so it grows along a
//   sparse surface): a stray floats 5 mm or more in front of the surface
//   along its ray and has no such neighbours; an isolated speck does not
//   reach the count.
// - the 8 mm area cells share their area among the points inside, so a cell
//   that the band cuts, or that the surface only clips, gives its few points
//   the area of a whole cell: on a band of 40-100 voxels the centroid moved
//   by up to 2 mm. Here each point's area comes from the local density
//   instead, pi r_k^2 / k with r_k the distance to its k-th nearest
//   neighbour (k = 8): it does not depend on where a grid lies, counts a
//   patch once however many scans saw it (the voxels did that), and gives a
//   sparsely sampled grazing point the larger area it stands for.
// The largest distance is the kTipRank-th farthest point, so a lone speck
// does not set it. Candidates are the voxels within band_mm + kMarginMm of
// the filtered cloud's largest distance (a few hundred on a leg's end); the
// neighbour searches are brute force over them. Memory is reserved once.
//
// The extreme heights: the filter trims a rounded neck's lowest end the same
// way (measured 2.5 mm on a family 2 carcass, docs/planning.md). The
// candidates are the voxels within kMarginMm of the filtered extreme (and,
// for the neck, within the radius of the centre line), put back as above;
// the extreme is taken over the kept and put-back ones.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::plan {

// The voxel centroids before the outlier filter and its verdict per point
// (kept empty: every point counts as kept).
struct TipCloud {
  std::span<const cloud::Point> voxels;
  std::span<const std::uint8_t> kept;
};

struct TipEstimate {
  Vec3 tip = Vec3::Zero();
  std::size_t points = 0;  // in the band
  double sd_z = 0;         // area-weighted standard deviation of z in the band
  double d_max = 0;        // the largest distance from the centre line
  // Completeness of the band (band_support.hpp): the centre and radius of
  // the round end (sphere) fitted to the band, and the band centroid's
  // height minus that centre's: the centroid's shift by what is not seen.
  bool end_fitted = false;  // false: the band fits no sphere
  Vec3 end_centre = Vec3::Zero();
  double end_radius = 0;
  double centroid_shift_z = 0;
  // For a lopsided band with the scan poses given (tip_visibility.hpp): the
  // band's missing area, of it what a scan pose sees, and how far that part
  // would move the centroid in height.
  bool hole_checked = false;
  double missing_mm2 = 0, missing_seen_mm2 = 0, hole_shift_z = 0;
  double beyond_seen_mm2 = 0;  // the round end beyond the largest distance, missing but seen by a pose
};

enum class TipStatus { Ok, TooManyCandidates, Empty };

class EndFinder {
 public:
  static constexpr std::size_t kTipRank = 4;
  // A leg's end puts a few hundred voxels among the candidates.
  static constexpr std::size_t kMaxCandidates = 16384;

  void reserve(std::size_t max_candidates);
  // side 0: the points with y below the centre line's, 1: above; only points
  // with z in [z_lo, z_hi]. d_filtered: the largest distance on the filtered
  // cloud (sets which voxels are candidates).
  TipStatus find(const TipCloud& in, const Eigen::Vector2d& centre, double z_lo, double z_hi, int side,
                 double d_filtered, double band_mm, TipEstimate& out);
  // The lowest (dir < 0) or highest (dir > 0) z of the voxels within radius
  // (horizontal; radius <= 0: anywhere) of centre, starting from the
  // filtered cloud's extreme z_filtered (never beyond it in the other
  // direction); its support: the points within band_mm of it and the
  // standard deviation of their z.
  struct Extreme {
    double z = 0;
    std::size_t points = 0;
    double sd_z = 0;
  };
  TipStatus extreme_z(const TipCloud& in, const Eigen::Vector2d& centre, double radius, double z_filtered, int dir,
                      double band_mm, Extreme& out);
  [[nodiscard]] std::size_t capacity() const { return cap_; }
  // The last find's candidates and which of them count (kept or put back).
  [[nodiscard]] std::span<const cloud::Point> candidates() const { return cand_; }
  [[nodiscard]] std::span<const std::uint8_t> counted() const { return good_; }
  // and each one's area in the band (0: not in it)
  [[nodiscard]] std::span<const double> band_area() const { return area_; }

 private:
  void put_back_removed();

  std::size_t cap_ = 0;
  std::vector<cloud::Point> cand_;
  std::vector<double> dist_;
  std::vector<std::uint8_t> good_, next_;
  std::vector<double> area_;  // a band point's area (0: not in the band)
};

}  // namespace ovicut::plan
