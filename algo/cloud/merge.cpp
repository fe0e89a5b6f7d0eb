#include "algo/cloud/merge.hpp"

#include <cmath>

namespace ovicut::cloud {
namespace {
template <typename Sink>
void merge_into(const RigidF& M, const CropSet& crop, std::span<const Point> scan, MergeCounts& c, Sink&& sink) {
  c.in += scan.size();
  const bool any_crop = crop.size() > 0;
  for (const Point& s : scan) {
    if (!std::isfinite(s.x()) || !std::isfinite(s.y()) || !std::isfinite(s.z())) {
      ++c.invalid;
      continue;
    }
    const Point q = M.apply(s);
    if (any_crop && crop.cropped(q)) {
      ++c.cropped;
      continue;
    }
    if (!sink(q)) ++c.overflow;
  }
}
}  // namespace

void merge_scan(const RigidF& M, const CropSet& crop, std::span<const Point> scan, PointCloud& out,
                MergeCounts& counts) {
  merge_into(M, crop, scan, counts, [&](const Point& q) { return out.push_back(q); });
}

void merge_scan(const RigidF& M, const CropSet& crop, std::span<const Point> scan, VoxelGrid& out,
                MergeCounts& counts) {
  merge_into(M, crop, scan, counts, [&](const Point& q) { return out.insert(q); });
}

void merge_carcass_scan(const Pose& Y, const Pose& A, const Pose& X, const CropSet& crop, std::span<const Point> scan,
                        VoxelGrid& out, MergeCounts& counts) {
  merge_scan(to_float(scan_to_base(Y, A, X)), crop, scan, out, counts);
}

}  // namespace ovicut::cloud
