#pragma once
// VoxelGrid: voxel-grid downsampling with a hash table (no sort), in memory
// reserved once by reserve() and reused from carcass to carcass by clear().
// Each occupied voxel keeps the sum and count of its points; centroids()
// gives one point per voxel (the mean of its points), in first-touch order.
//
// The table is open addressing with linear probing over 2^k slots (at least
// twice max_voxels). Its hash keeps 4x4x4-voxel blocks together (the block
// is hashed, the voxel's place in the block is the low 6 bits of the slot),
// so a scan, which sweeps the surface row by row, touches the table in a few
// cache-resident regions instead of at random.
//
// Coordinates are quantised to 21 bits per axis around the origin: points
// farther than 2^20 voxels from it are refused like a full grid (insert()
// returns false).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

class VoxelGrid {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static constexpr std::uint64_t kEmpty = 0;  // keys are stored + 1
  static constexpr int kBias = 1 << 20;

  VoxelGrid() = default;
  // Allocates for up to max_voxels voxels of edge voxel_mm (> 0). The only
  // allocation; calling it again with the same arguments allocates nothing.
  void reserve(std::size_t max_voxels, float voxel_mm);
  void clear();  // forgets every voxel, keeps the memory

  // Adds a point. False (point not added) when the grid already holds
  // max_voxels voxels and p falls in a new one, or p is out of range.
  bool insert(const Point& p) {
    const float inv = inv_;
    const float fx = p.x() * inv + static_cast<float>(kBias);
    const float fy = p.y() * inv + static_cast<float>(kBias);
    const float fz = p.z() * inv + static_cast<float>(kBias);
    if (!(fx >= 0.f && fy >= 0.f && fz >= 0.f && fx < kMaxCoord && fy < kMaxCoord && fz < kMaxCoord)) return false;
    const auto ix = static_cast<std::uint32_t>(fx), iy = static_cast<std::uint32_t>(fy),
               iz = static_cast<std::uint32_t>(fz);
    const std::uint32_t s = find_or_add(ix, iy, iz);
    if (s == kNone) return false;
    Slot& e = slots_[s];
    e.sx += p.x();
    e.sy += p.y();
    e.sz += p.z();
    ++e.n;
    return true;
  }

  // Adds every voxel of another grid of the same voxel size. Returns false
  // if some did not fit (their points are dropped).
  bool merge(const VoxelGrid& other);

  [[nodiscard]] std::size_t size() const { return used_.size(); }
  [[nodiscard]] std::size_t max_voxels() const { return max_voxels_; }
  [[nodiscard]] float voxel_mm() const { return voxel_; }
  // Appends one centroid per voxel to out (as many as fit). Returns the count appended.
  std::size_t centroids(PointCloud& out) const;

  // Integer voxel coordinates of p (biased, as used in keys).
  struct Cell {
    std::uint32_t x, y, z;
  };
  [[nodiscard]] Cell cell_of(const Point& p) const {
    return Cell{static_cast<std::uint32_t>(p.x() * inv_ + static_cast<float>(kBias)),
                static_cast<std::uint32_t>(p.y() * inv_ + static_cast<float>(kBias)),
                static_cast<std::uint32_t>(p.z() * inv_ + static_cast<float>(kBias))};
  }
  // The slot of a voxel, or kNone if it is empty; slot indices are < slot_count().
  [[nodiscard]] std::uint32_t find(Cell c) const;
  [[nodiscard]] std::uint32_t count_at(std::uint32_t slot) const { return slots_[slot].n; }
  [[nodiscard]] std::size_t slot_count() const { return nslots_; }
  // Slot index of the i-th voxel in first-touch order.
  [[nodiscard]] std::uint32_t used_slot(std::size_t i) const { return used_[i]; }

 private:
  static constexpr float kMaxCoord = static_cast<float>(1u << 21);
  struct Slot {
    std::uint64_t key = kEmpty;  // voxel key + 1; 0 = empty
    float sx = 0, sy = 0, sz = 0;
    std::uint32_t n = 0;
  };
  static std::uint64_t key_of(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return ((std::uint64_t{x} << 42) | (std::uint64_t{y} << 21) | std::uint64_t{z}) + 1;
  }
  [[nodiscard]] std::uint32_t home(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    std::uint64_t h = (std::uint64_t{x >> 2} * 0x9E3779B97F4A7C15ull) ^
                      (std::uint64_t{y >> 2} * 0xC2B2AE3D27D4EB4Full) ^ (std::uint64_t{z >> 2} * 0x165667B19E3779F9ull);
    h ^= h >> 29;
    const std::uint64_t local = (x & 3u) | ((y & 3u) << 2) | ((z & 3u) << 4);
    return static_cast<std::uint32_t>(((h << 6) | local) & mask_);
  }
  std::uint32_t find_or_add(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    if (nslots_ == 0) return kNone;
    const std::uint64_t k = key_of(x, y, z);
    std::uint32_t s = home(x, y, z);
    for (;;) {
      Slot& e = slots_[s];
      if (e.key == k) return s;
      if (e.key == kEmpty) {
        if (used_.size() == max_voxels_) return kNone;
        e.key = k;
        used_.push_back(s);  // capacity reserved: never reallocates
        return s;
      }
      s = (s + 1) & mask_;
    }
  }

  // calloc'd: the kernel's zero pages, so only the pages a carcass touches
  // are ever faulted in (a 2^21-slot table is 48 MB).
  struct Free {
    void operator()(Slot* p) const { std::free(p); }
  };
  std::unique_ptr<Slot[], Free> slots_;
  std::size_t nslots_ = 0;
  std::vector<std::uint32_t> used_;
  std::size_t max_voxels_ = 0;
  std::uint32_t mask_ = 0;
  float voxel_ = 1.f, inv_ = 1.f;
};

}  // namespace ovicut::cloud
