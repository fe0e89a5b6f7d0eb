#include "algo/plan/sparse_end.hpp"

#include <array>
#include <cmath>

namespace ovicut::plan {
namespace {
constexpr double kConeTan = 1.0;       // 45 deg either side of the current direction
constexpr double kMinStepMm = 1.0;     // a step must make headway
constexpr double kLateralSlack = 1.0;  // mm: noise across the strip
}  // namespace

std::size_t continue_over_sparse(std::span<const cloud::Point> slab, std::span<const cloud::Point> sparse,
                                 std::span<const Eigen::Vector2d> covered, std::vector<Eigen::Vector2d>& rs,
                                 bool at_front, const SparseEndParams& prm) {
  if (rs.size() < 3 || sparse.empty()) return 0;
  const std::size_t n = rs.size();
  Eigen::Vector2d end = at_front ? rs[0] : rs[n - 1];
  const Eigen::Vector2d inner = at_front ? rs[2] : rs[n - 3];
  Eigen::Vector2d t = end - inner;
  if (t.norm() < 1e-9) return 0;
  t.normalize();
  std::array<Eigen::Vector2d, kMaxSparseSteps> added;
  std::size_t count = 0;
  double total = 0;
  while (count < added.size() && total < prm.max_mm && rs.size() + count < rs.capacity()) {
    double best = kMinStepMm;
    Eigen::Vector2d next = end;
    for (const auto points : {slab, sparse})
      for (const auto& p : points) {
        // near the plane only: on a sloped surface the slab's points lie up
        // to slab_mm above or below it, and so off the cut in x and y
        if (std::abs(p.z() - prm.z0) > prm.near_plane_mm) continue;
        const Eigen::Vector2d d = p.head<2>().cast<double>() - end;
        const double ahead = d.dot(t);
        if (ahead <= best || ahead > prm.step_mm) continue;
        if ((d - ahead * t).norm() > kConeTan * ahead + kLateralSlack) continue;
        best = ahead;
        next = p.head<2>().cast<double>();
      }
    if (best <= kMinStepMm) break;
    const double cover2 = prm.cover_mm * prm.cover_mm;
    bool taken = false;
    for (const Eigen::Vector2d& c : covered) taken = taken || (c - next).squaredNorm() <= cover2;
    if (taken) break;
    // the direction follows the strip, smoothed so one noisy point does not turn it
    t = (t + (next - end).normalized()).normalized();
    total += (next - end).norm();
    end = next;
    added[count++] = next;
  }
  if (count == 0) return 0;
  if (at_front) {
    rs.insert(rs.begin(), count, Eigen::Vector2d::Zero());
    for (std::size_t i = 0; i < count; ++i) rs[count - 1 - i] = added[i];
  } else {
    for (std::size_t i = 0; i < count; ++i) rs.push_back(added[i]);
  }
  return count;
}

}  // namespace ovicut::plan
