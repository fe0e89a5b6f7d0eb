#pragma once
// The centre line of cutting-scheme.md: the vertical line through the
// centroid of the carcass surface in the middle third of its height,
// weighted by area, each patch counted once however many scans saw it.
//
// The surface is measured by its horizontal cross-sections: the middle third
// is cut into slices of kSliceMm; a slice of thickness t holds the area
// t * length / |n_h| of the surface whose cross-section there has that
// contour length (n_h: the horizontal part of the unit normal). On the
// carcass's middle third the surface is near vertical: dropping 1 / |n_h|
// moves the truth's centroid by at most 0.06 mm (measured, docs/planning.md),
// so each slice weighs its contour by length alone.
//
// Per slice the contour is followed in polar angle about a point inside the
// section (the mean of the slice's occupied kNodeMm cells): the body's
// sections in the middle third are convex (star-shaped about any inner
// point), and the visible part is the back and both flanks. The slice's
// points fall in kBins angle bins; each bin's node is at the median radius
// of its points at their mean angle. So each part of the contour counts once
// per bin however densely it was sampled, the noise is averaged before any
// length is measured, and a stray in front of the surface does not move the
// node. The length is the polyline through the nodes in angle order; a gap
// in the sampling (a flank seen at grazing angles, its points far apart
// along the contour) is bridged by one link up to kMaxLinkMm; a longer gap
// (the opened belly) is not. Each link counts its length at its midpoint.
//
// The points are the voxels before the outlier filter: the filter removes
// real surface where the scans see it at grazing angles (a third of a
// flank's voxels; two thirds with half the points: docs/planning.md). A bin
// takes its kept points only; a bin where the filter kept none (a sparsely
// seen flank) takes all its points, and its node is kept only when a node of
// the slice above or below, in the same or the next bin, lies within
// kConsistMm of it: the surface continues across slices, a stray does not.
//
// A contour's two ends are bin means, inside the visible curve's ends by the
// arc from the bin's inner edge to the mean (the curve covers twice that of
// the bin), or, where the samples near the end lie farther apart than a bin
// (a flank seen at grazing incidence: the spacing grows as 1 / cos), by half
// the end link (the curve's end falls anywhere between two samples): each
// end adds the larger. Against the exact visible-area truth this took the
// centre line's bias in x from +0.6..+1.0 mm to +0.3..+0.7 mm on
// both shape families (docs/planning.md).
//
// Memory is reserved once (reserve); estimate() allocates nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "algo/cloud/huge_alloc.hpp"
#include "algo/cloud/point_cloud.hpp"

namespace ovicut::plan {

// The height range of a cloud and its middle third.
struct MiddleThird {
  double z_min = 0, z_max = 0;  // the cloud's lowest and highest point
  double lo = 0, hi = 0;        // z_min + h / 3, z_min + 2 h / 3
};
MiddleThird middle_third(std::span<const cloud::Point> pts);

struct CentreEstimate {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::size_t points = 0;  // in the middle third
  double length_mm = 0;    // total contour length over the slices
  double spread_mm = 0;    // length-weighted rms horizontal distance from the centre
};

class CentreLine {
 public:
  static constexpr double kSliceMm = 5.0;
  static constexpr double kNodeMm = 4.0;
  static constexpr double kMaxLinkMm = 25.0;
  static constexpr int kBins = 180;
  static constexpr double kConsistMm = 8.0;
  static constexpr std::size_t kMaxSlices = 400;
  // For clouds of up to max_points points in the middle third.
  void reserve(std::size_t max_points);
  // The centre line of pts between heights lo and hi; kept: the outlier
  // filter's verdict per point (empty: all kept); false when no slice holds
  // a contour.
  bool estimate(std::span<const cloud::Point> pts, std::span<const std::uint8_t> kept, double lo, double hi,
                CentreEstimate& out);

 private:
  struct Key {
    std::uint64_t key;  // slice, cell x, cell y
    float x, y;
    bool kept;
  };
  struct Polar {
    int bin;
    bool kept;
    float r, theta;
  };
  struct Bin {
    int n = 0;  // 0: no node
    float theta = 0, r = 0;
    bool kept = false;  // from kept points
  };
  // The nodes of slice s from its points keys_[first, last).
  void bin_slice(std::size_t first, std::size_t last, std::size_t s);
  // Drops the nodes from removed points that no node of a neighbouring
  // slice confirms.
  void confirm(std::size_t slices);
  // Adds slice s's contour to the sums.
  void measure_slice(std::size_t s);
  void add(const Eigen::Vector2d& at, double len);
  [[nodiscard]] Bin& bin(std::size_t s, int k) { return grid_[s * kBins + static_cast<std::size_t>(k)]; }
  [[nodiscard]] Eigen::Vector2d xy(std::size_t s, const Bin& b) const {
    return c0_[s] + static_cast<double>(b.r) * Eigen::Vector2d(std::cos(b.theta), std::sin(b.theta));
  }
  // The large arrays in 2 MB pages (huge_alloc.hpp): a carcass's first
  // touches of them were ~680 4 KB page faults, a few ms of system time.
  template <typename T>
  using Array = std::vector<T, cloud::HugePageAllocator<T>>;
  Array<Key> keys_;
  Array<Polar> polar_;
  std::vector<int> seq_;             // the occupied bins in angle order
  Array<Bin> grid_;                  // kMaxSlices x kBins
  std::vector<Eigen::Vector2d> c0_;  // per slice: the polar origin
  Array<char> drop_;                 // per grid bin
  double length_ = 0;
  Eigen::Vector2d moment_ = Eigen::Vector2d::Zero();
  double second_ = 0;
};

}  // namespace ovicut::plan
