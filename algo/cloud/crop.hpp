#pragma once
// Crop boxes: axis-aligned boxes in {O2} whose points are fixture (the hook,
// the clamp jaws) and are removed before anything else (cutting-scheme.md).
// A fixed set of at most kMaxCropBoxes; add() refuses more.
#include <array>
#include <cstddef>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

struct Box {
  Point min = Point::Zero();
  Point max = Point::Zero();
  [[nodiscard]] bool contains(const Point& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y() && p.z() >= min.z() &&
           p.z() <= max.z();
  }
};

class CropSet {
 public:
  static constexpr std::size_t kMaxCropBoxes = 16;
  bool add(const Box& b) {
    if (n_ == kMaxCropBoxes) return false;
    boxes_[n_++] = b;
    return true;
  }
  [[nodiscard]] std::size_t size() const { return n_; }
  // True if p lies in any box (then it is fixture and dropped).
  [[nodiscard]] bool cropped(const Point& p) const {
    for (std::size_t i = 0; i < n_; ++i)
      if (boxes_[i].contains(p)) return true;
    return false;
  }

 private:
  std::array<Box, kMaxCropBoxes> boxes_{};
  std::size_t n_ = 0;
};

}  // namespace ovicut::cloud
