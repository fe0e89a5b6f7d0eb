#include "pcl_pipeline.hpp"

#include <pcl/common/transforms.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <time.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace ovicut::bench {
namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
double cpu_now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
}  // namespace

PclTimes run_pcl_pipeline(const std::vector<std::string>& files, const std::vector<Eigen::Matrix4f>& M,
                          const std::array<float, 7>& slab_z, float half, float leaf_mm, int k) {
  PclTimes t;
  const double cpu0 = cpu_now_ms();
  const std::size_t n = files.size();
  std::vector<Cloud> scans(n);
  std::vector<int> bad(n, 0);

  auto t0 = Clock::now();
  auto work = [&](std::size_t first) {
    pcl::PLYReader reader;
    for (std::size_t i = first; i < n; i += 2)
      if (reader.read(files[i], scans[i]) != 0) bad[i] = 1;
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  t.read_ms = ms_since(t0);
  for (std::size_t i = 0; i < n; ++i)
    if (bad[i]) throw std::runtime_error("PCL could not read " + files[i]);

  t0 = Clock::now();
  Cloud::Ptr merged(new Cloud);
  std::size_t total = 0;
  for (const auto& s : scans) total += s.size();
  merged->reserve(total);
  Cloud moved;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::transformPointCloud(scans[i], moved, M[i]);
    *merged += moved;
  }
  t.merge_ms = ms_since(t0);
  t.points = merged->size();

  t0 = Clock::now();
  Cloud::Ptr voxels(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(merged);
  vg.setLeafSize(leaf_mm, leaf_mm, leaf_mm);
  vg.filter(*voxels);
  t.voxel_ms = ms_since(t0);
  t.voxels = voxels->size();

  t0 = Clock::now();
  Cloud::Ptr kept(new Cloud);
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(voxels);
  sor.setMeanK(k);
  sor.setStddevMulThresh(1.0);
  sor.filter(*kept);
  t.sor_ms = ms_since(t0);
  t.kept = kept->size();

  t0 = Clock::now();
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(kept);
  pass.setFilterFieldName("z");
  Cloud slab;
  for (float z : slab_z) {
    pass.setFilterLimits(z - half, z + half);
    pass.filter(slab);
    t.slab_points += slab.size();
  }
  t.slabs_ms = ms_since(t0);
  t.cpu_ms = cpu_now_ms() - cpu0;
  return t;
}

}  // namespace ovicut::bench
