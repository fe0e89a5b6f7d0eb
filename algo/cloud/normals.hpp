#pragma once
// Surface normal at a point from its k nearest neighbours (the eigenvector of
// the smallest eigenvalue of their covariance), oriented so that it points
// away from `inside` (a point known to be inside the body). Unit vector;
// zero if fewer than 3 neighbours are found or they are collinear.
#include <cstddef>

#include "algo/cloud/point_buckets.hpp"

namespace ovicut::cloud {

inline constexpr std::size_t kMaxNormalK = 64;

Eigen::Vector3f normal_at(const PointBuckets& index, const Point& q, std::size_t k, const Point& inside);

}  // namespace ovicut::cloud
