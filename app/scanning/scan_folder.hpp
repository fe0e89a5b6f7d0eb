#pragma once
// One carcass's scan folder (spec interfaces.md): DIR/poses.csv (a line per
// scan: file name, then the 16 numbers of A_i = {O1}->{E1}, row-major, mm;
// '#' comments and blank lines allowed) and the scan files it names.
//
// read_poses() refuses a malformed line as "FILE:LINE: what": not 17 fields,
// a bad number, a last row other than 0 0 0 1, a rotation not orthonormal
// with determinant +1 to within 1e-3 (closer ones are re-orthonormalised),
// more scans than the capacity, or no scans at all.
//
// ScanMerger reads every scan, moves it into {O2} (Q_i = Y^-1 A_i X D_i),
// drops crop-box points and feeds a voxel grid: the full-resolution merged
// cloud is never stored. It runs on `threads` threads (1 or 2; each reads
// every other scan into its own reserved reader and voxel grid, the grids
// are merged at the end, so the result does not depend on timing).
// All memory is reserved by reserve(); the same from carcass to carcass.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "algo/cloud/crop.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "app/scanning/scan_file.hpp"

namespace ovicut::app {

struct ScanEntry {
  std::string file;  // as written in poses.csv
  Pose A;            // {O1}->{E1}
  std::size_t line = 0;
};

Expected<std::vector<ScanEntry>, FileError> read_poses(const std::string& dir, std::size_t max_scans);

struct MergeStats {
  std::size_t scans = 0;
  std::size_t points_in = 0;  // points read
  std::size_t cropped = 0, overflow = 0;
};

class ScanMerger {
 public:
  void reserve(std::size_t max_points_per_scan, std::size_t max_voxels, float voxel_mm, int threads);
  // progress(done, n) is called from the calling thread after each of its scans (may be empty).
  Expected<MergeStats, FileError> merge(const std::string& dir, const std::vector<ScanEntry>& scans, const Pose& X,
                                        const Pose& Y, const cloud::CropSet& crop,
                                        const std::function<void(std::size_t, std::size_t)>& progress);
  // The merged voxel grid (valid after merge()).
  [[nodiscard]] const cloud::VoxelGrid& grid() const { return grids_[0]; }

 private:
  int threads_ = 1;
  std::vector<ScanReader> readers_;
  std::vector<cloud::VoxelGrid> grids_;
};

}  // namespace ovicut::app
