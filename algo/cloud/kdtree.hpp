#pragma once
// A nanoflann k-d tree over a span of points (the points must outlive it).
// build() lets nanoflann allocate its node pool (malloc, bounded by the
// number of points); queries with caller-provided result arrays allocate
// nothing. Used off the control cycle only (planning).
#include <nanoflann.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

struct SpanAdaptor {
  std::span<const Point> pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<Eigen::Index>(d)]; }
  template <class BBOX>
  bool kdtree_get_bbox(BBOX&) const {
    return false;
  }
};

class KdTree {
 public:
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, SpanAdaptor>, SpanAdaptor, 3,
                                                    std::uint32_t>;
  void build(std::span<const Point> pts) {
    adaptor_.pts = pts;
    index_ = std::make_unique<Index>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    index_->buildIndex();
  }
  [[nodiscard]] bool empty() const { return !index_ || adaptor_.pts.empty(); }
  // k nearest (k <= capacity of idx/d2). Returns how many were found.
  std::size_t knn(const Point& q, std::size_t k, std::uint32_t* idx, float* d2) const {
    return static_cast<std::size_t>(index_->knnSearch(q.data(), k, idx, d2));
  }
  // Index of the nearest point (tree must not be empty).
  [[nodiscard]] std::uint32_t nearest(const Point& q) const {
    std::uint32_t i = 0;
    float d = 0;
    index_->knnSearch(q.data(), 1, &i, &d);
    return i;
  }
  [[nodiscard]] const Point& point(std::uint32_t i) const { return adaptor_.pts[i]; }

 private:
  SpanAdaptor adaptor_;
  std::unique_ptr<Index> index_;
};

}  // namespace ovicut::cloud
