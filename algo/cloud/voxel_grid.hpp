#pragma once
// VoxelGrid: voxel-grid downsampling with a hash table (no sort), in memory
// reserved once by reserve() and reused from carcass to carcass by clear().
// Each occupied voxel keeps the sum and count of its points; centroids()
// gives one point per voxel (the mean of its points), in first-touch order.
//
// Layout: the voxels are dense arrays in first-touch order (key, sums and
// count, table slot), indexed 0..size()-1; the hash table holds only a
// 4-byte voxel index + 1 per slot (0 = empty), open addressing with linear
// probing over 2^k slots (at least twice max_voxels). The hash keeps
// 16x16x16-voxel superblocks together in 4 KB pages of the table (home()),
// so a scan, which sweeps the surface row by row, touches the table in a
// few cache-resident regions instead of at random. insert() remembers the last voxel it touched: consecutive scan
// points in the same voxel skip the table, and a small cache of recent
// voxels serves most of the others.
//
// The memory is one anonymous mapping (the kernel's zero pages: only what a
// carcass touches is ever faulted in, the same from carcass to carcass),
// advised for transparent huge pages: 2 MB pages make a carcass's first
// touches a few dozen page faults instead of thousands (measured: `ovicut
// plan` spent more CPU time in 4 KB faults of the table than the 2 MB
// pages cost to clear).
//
// Coordinates are quantised to 21 bits per axis around the origin: points
// farther than 2^20 voxels from it are refused like a full grid (insert()
// returns false).
#include <cstddef>
#include <cstdint>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::cloud {

class VoxelGrid {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static constexpr int kBias = 1 << 20;

  VoxelGrid() = default;
  ~VoxelGrid();
  VoxelGrid(const VoxelGrid&) = delete;
  VoxelGrid& operator=(const VoxelGrid&) = delete;
  VoxelGrid(VoxelGrid&& o) noexcept { swap(o); }
  VoxelGrid& operator=(VoxelGrid&& o) noexcept {
    swap(o);
    return *this;
  }

  // Allocates for up to max_voxels voxels of edge voxel_mm (> 0). The only
  // allocation; calling it again with the same max_voxels allocates nothing.
  void reserve(std::size_t max_voxels, float voxel_mm);
  void clear();  // forgets every voxel, keeps the memory

  // Adds a point. False (point not added) when the grid already holds
  // max_voxels voxels and p falls in a new one, or p is out of range.
  bool insert(const Point& p) { return insert_index(p) != kNone; }
  // The same, returning the voxel's index (< size()) or kNone.
  std::uint32_t insert_index(const Point& p) {
    if (nslots_ == 0) return kNone;
    const float inv = inv_;
    const float fx = p.x() * inv + static_cast<float>(kBias);
    const float fy = p.y() * inv + static_cast<float>(kBias);
    const float fz = p.z() * inv + static_cast<float>(kBias);
    if (!(fx >= 0.f && fy >= 0.f && fz >= 0.f && fx < kMaxCoord && fy < kMaxCoord && fz < kMaxCoord)) return kNone;
    const auto ix = static_cast<std::uint32_t>(fx), iy = static_cast<std::uint32_t>(fy),
               iz = static_cast<std::uint32_t>(fz);
    const std::uint64_t k = key_of(ix, iy, iz);
    std::uint32_t v = last_voxel_;
    if (k != last_key_) {
      Recent& r = recent_[(k * 0x9E3779B97F4A7C15ull) >> (64 - kRecentBits)];
      if (r.key == k) {
        v = r.v;
      } else {
        v = find_or_add(k, ix, iy, iz);
        if (v == kNone) return kNone;
        r = Recent{k, v};
      }
      last_key_ = k;
      last_voxel_ = v;
    }
    Voxel& e = voxels_[v];
    e.sx += p.x();
    e.sy += p.y();
    e.sz += p.z();
    ++e.n;
    return v;
  }

  // Adds every voxel of another grid of the same voxel size. Returns false
  // if some did not fit (their points are dropped).
  bool merge(const VoxelGrid& other);

  [[nodiscard]] std::size_t size() const { return size_; }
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
  // The index (< size()) of a voxel, or kNone if it is empty.
  [[nodiscard]] std::uint32_t find(Cell c) const {
    if (nslots_ == 0) return kNone;
    const std::uint64_t k = key_of(c.x, c.y, c.z);
    std::uint32_t s = home(c.x, c.y, c.z);
    for (;;) {
      const std::uint32_t t = table_[s];
      if (t == 0) return kNone;
      if (keys_[t - 1] == k) return t - 1;
      s = (s + 1) & mask_;
    }
  }
  // The number of points in voxel i (< size()), and its cell.
  [[nodiscard]] std::uint32_t count_at(std::uint32_t i) const { return voxels_[i].n; }
  [[nodiscard]] Cell cell_at(std::uint32_t i) const {
    const std::uint64_t k = keys_[i] - 1;
    return Cell{static_cast<std::uint32_t>(k >> 42), static_cast<std::uint32_t>((k >> 21) & 0x1fffffu),
                static_cast<std::uint32_t>(k & 0x1fffffu)};
  }

 private:
  static constexpr float kMaxCoord = static_cast<float>(1u << 21);
  struct Voxel {
    float sx, sy, sz;
    std::uint32_t n;
  };
  // A direct-mapped cache of recently touched voxels (key -> index) in front
  // of the table: a scan row revisits the voxels of the rows just before it,
  // and this small array stays in the first-level caches where the table
  // and the key array do not.
  static constexpr int kRecentBits = 11;
  struct Recent {
    std::uint64_t key;  // 0: empty
    std::uint32_t v;
  };
  static std::uint64_t key_of(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return ((std::uint64_t{x} << 42) | (std::uint64_t{y} << 21) | std::uint64_t{z}) + 1;
  }
  // The table is cut into 1024-slot (4 KB) pages: a 16x16x16-voxel
  // superblock is hashed to a page, the voxel's place in it to a slot of
  // that page. A surface crosses a superblock in a few hundred voxels, so a
  // scan row works in a few dozen pages (cache-resident) and a carcass
  // touches a small part of the table, not every page of it.
  [[nodiscard]] std::uint32_t home(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    std::uint64_t h = (std::uint64_t{x >> 4} * 0x9E3779B97F4A7C15ull) ^
                      (std::uint64_t{y >> 4} * 0xC2B2AE3D27D4EB4Full) ^ (std::uint64_t{z >> 4} * 0x165667B19E3779F9ull);
    h ^= h >> 29;
    const std::uint32_t l = (x & 15u) | ((y & 15u) << 4) | ((z & 15u) << 8);
    const std::uint32_t local = (l * 2654435761u) >> 22;  // 12 bits -> 10
    return static_cast<std::uint32_t>(((h << 10) | local) & mask_);
  }
  std::uint32_t find_or_add(std::uint64_t k, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    if (nslots_ == 0) return kNone;
    std::uint32_t s = home(x, y, z);
    for (;;) {
      const std::uint32_t t = table_[s];
      if (t == 0) {
        if (size_ == max_voxels_) return kNone;
        const auto v = static_cast<std::uint32_t>(size_++);
        table_[s] = v + 1;
        keys_[v] = k;
        slot_of_[v] = s;
        voxels_[v] = Voxel{0.f, 0.f, 0.f, 0u};
        return v;
      }
      if (keys_[t - 1] == k) return t - 1;
      s = (s + 1) & mask_;
    }
  }
  void swap(VoxelGrid& o) noexcept;

  void* mem_ = nullptr;  // one mapping: table_, keys_, slot_of_ + recent_, voxels_
  std::size_t mem_bytes_ = 0;
  std::uint32_t* table_ = nullptr;  // per slot: voxel index + 1, 0 = empty
  std::uint64_t* keys_ = nullptr;   // per voxel: key + 1
  std::uint32_t* slot_of_ = nullptr;
  Voxel* voxels_ = nullptr;
  Recent* recent_ = nullptr;  // 2^kRecentBits entries
  std::size_t nslots_ = 0, size_ = 0, max_voxels_ = 0;
  std::uint32_t mask_ = 0;
  std::uint64_t last_key_ = 0;  // 0: none (keys are stored + 1)
  std::uint32_t last_voxel_ = kNone;
  float voxel_ = 1.f, inv_ = 1.f;
};

}  // namespace ovicut::cloud
