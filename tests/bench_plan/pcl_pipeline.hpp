#pragma once
// The PCL 1.13 reference pipeline of the plan benchmark: the same
// stages as `ovicut plan` on the same files, with the library's own classes:
// read (pcl::PLYReader, two threads), merge (pcl::transformPointCloud into
// {O2}, concatenated), voxel grid (pcl::VoxelGrid, leaf 2 mm), statistical
// outlier filter on the voxelised cloud (pcl::StatisticalOutlierRemoval,
// k = 16, 1 sigma), 7 slabs (pcl::PassThrough on z). Compiled only when PCL
// is found; nothing else of ovicut includes PCL.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ovicut::bench {

struct PclTimes {
  double read_ms = 0, merge_ms = 0, voxel_ms = 0, sor_ms = 0, slabs_ms = 0;
  [[nodiscard]] double total_ms() const { return read_ms + merge_ms + voxel_ms + sor_ms + slabs_ms; }
  double cpu_ms = 0;  // CPU time of the process (all threads) over the whole pipeline
  std::size_t points = 0, voxels = 0, kept = 0, slab_points = 0;
};

// files[i] is moved by M[i] ({S} -> {O2}); slabs are |z - slab_z[j]| <= half.
PclTimes run_pcl_pipeline(const std::vector<std::string>& files, const std::vector<Eigen::Matrix4f>& M,
                          const std::array<float, 7>& slab_z, float half, float leaf_mm, int k);

}  // namespace ovicut::bench
