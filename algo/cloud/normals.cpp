#include "algo/cloud/normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>

namespace ovicut::cloud {

Eigen::Vector3f normal_at(const PointBuckets& index, const Point& q, std::size_t k, const Point& inside) {
  std::array<std::uint32_t, kMaxNormalK> idx{};
  std::array<float, kMaxNormalK> d2{};
  const std::size_t n = index.knn(q, std::min(k, kMaxNormalK), idx.data(), d2.data());
  if (n < 3) return Eigen::Vector3f::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += index.point(idx[i]).cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = index.point(idx[i]).cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.eigenvalues()(1) <= 1e-12) return Eigen::Vector3f::Zero();
  Eigen::Vector3f nrm = es.eigenvectors().col(0).cast<float>();
  if (nrm.dot(q - inside) < 0.f) nrm = -nrm;
  return nrm;
}

}  // namespace ovicut::cloud
