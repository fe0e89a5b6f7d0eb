#pragma once
// Merging scans into {O2}: each point of a scan (in {S}) is moved by its
// scan's transform Y^-1 A_i X (rigid.hpp), fixture points (crop.hpp) are
// dropped, and the rest is appended to the merged cloud (PointCloud) or fed
// straight into a voxel grid (voxel_grid.hpp), so the full-resolution merged
// cloud need never be stored. Non-finite points are dropped and counted.
#include <cstddef>
#include <span>

#include "algo/cloud/crop.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "algo/cloud/rigid.hpp"
#include "algo/cloud/voxel_grid.hpp"

namespace ovicut::cloud {

struct MergeCounts {
  std::size_t in = 0;        // points offered
  std::size_t cropped = 0;   // inside a crop box
  std::size_t invalid = 0;   // NaN or infinite
  std::size_t overflow = 0;  // no room left in the output
};

// Appends M*p for every p of `scan` that is finite and outside the crop set.
void merge_scan(const RigidF& M, const CropSet& crop, std::span<const Point> scan, PointCloud& out,
                MergeCounts& counts);

// The same, inserting into a voxel grid instead of a cloud.
void merge_scan(const RigidF& M, const CropSet& crop, std::span<const Point> scan, VoxelGrid& out, MergeCounts& counts);

// One scan of a carcass into the robot base {O2}: Q_i = Y^-1 A_i X D_i
// (spec cell.md), fixtures cropped, into the grid. The one merge step of
// both `ovicut plan` (scans from files) and the cell's plan worker (scans
// from memory): they differ only in where D_i and A_i come from.
void merge_carcass_scan(const Pose& Y, const Pose& A, const Pose& X, const CropSet& crop, std::span<const Point> scan,
                        VoxelGrid& out, MergeCounts& counts);

}  // namespace ovicut::cloud
