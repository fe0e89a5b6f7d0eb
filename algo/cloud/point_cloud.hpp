#pragma once
// PointCloud: points in one frame, in a buffer whose capacity is fixed when
// the cloud is made (from the configuration's capacities) and never grows.
// Storage is float (0.1 mm scanner precision at 2 m needs far less than
// float's ~0.2 um there) to halve memory and bandwidth against double.
// push_back on a full cloud returns false; the caller reports the overflow.
// Large buffers are huge-page mappings (huge_alloc.hpp).
#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "algo/cloud/huge_alloc.hpp"

namespace ovicut::cloud {

using Point = Eigen::Vector3f;

class PointCloud {
 public:
  PointCloud() = default;
  explicit PointCloud(std::size_t capacity) { points_.reserve(capacity); }

  // Reserves once; a cloud that already holds this capacity keeps its memory.
  void reserve(std::size_t capacity) { points_.reserve(capacity); }

  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] std::size_t capacity() const { return points_.capacity(); }
  [[nodiscard]] bool empty() const { return points_.empty(); }
  [[nodiscard]] bool full() const { return points_.size() == points_.capacity(); }

  bool push_back(const Point& p) {
    if (full()) return false;
    points_.push_back(p);
    return true;
  }
  void clear() { points_.clear(); }  // keeps the capacity
  // Shrinks the visible size (e.g. after an in-place filter); never grows.
  void truncate(std::size_t n) {
    if (n < points_.size()) points_.resize(n);
  }
  // Sets the size to n within the capacity (new points are left
  // uninitialised: Vector3f's default constructor does nothing), for filling
  // through data(). Returns false, changing nothing, when n > capacity().
  bool resize(std::size_t n) {
    if (n > points_.capacity()) return false;
    points_.resize(n);
    return true;
  }
  Point* data() { return points_.data(); }
  const Point* data() const { return points_.data(); }

  Point& operator[](std::size_t i) { return points_[i]; }
  const Point& operator[](std::size_t i) const { return points_[i]; }
  [[nodiscard]] std::span<const Point> points() const { return points_; }
  [[nodiscard]] std::span<Point> points() { return points_; }

 private:
  // aligned_allocator is not needed: Vector3f has no alignment requirement.
  std::vector<Point, HugePageAllocator<Point>> points_;
};

}  // namespace ovicut::cloud
