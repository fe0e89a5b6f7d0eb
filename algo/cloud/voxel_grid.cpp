#include "algo/cloud/voxel_grid.hpp"

#include <sys/mman.h>

#include <cstring>
#include <utility>

namespace ovicut::cloud {
namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
std::size_t round_up(std::size_t n, std::size_t a) { return (n + a - 1) / a * a; }
}  // namespace

VoxelGrid::~VoxelGrid() {
  if (mem_) ::munmap(mem_, mem_bytes_);
}

void VoxelGrid::swap(VoxelGrid& o) noexcept {
  std::swap(mem_, o.mem_);
  std::swap(mem_bytes_, o.mem_bytes_);
  std::swap(table_, o.table_);
  std::swap(keys_, o.keys_);
  std::swap(slot_of_, o.slot_of_);
  std::swap(voxels_, o.voxels_);
  std::swap(recent_, o.recent_);
  std::swap(nslots_, o.nslots_);
  std::swap(size_, o.size_);
  std::swap(max_voxels_, o.max_voxels_);
  std::swap(mask_, o.mask_);
  std::swap(last_key_, o.last_key_);
  std::swap(last_voxel_, o.last_voxel_);
  std::swap(voxel_, o.voxel_);
  std::swap(inv_, o.inv_);
}

void VoxelGrid::reserve(std::size_t max_voxels, float voxel_mm) {
  std::size_t n = 64;
  while (n < 2 * max_voxels) n *= 2;
  if (nslots_ != n || max_voxels_ != max_voxels) {
    if (mem_) ::munmap(mem_, mem_bytes_);
    mem_ = nullptr;
    // Each array starts on a huge-page boundary, so that one carcass's
    // touches fault in whole 2 MB pages of one array only.
    const std::size_t table_b = round_up(n * sizeof(std::uint32_t), kHugePage);
    const std::size_t keys_b = round_up(max_voxels * sizeof(std::uint64_t), kHugePage);
    const std::size_t slot_raw = round_up(max_voxels * sizeof(std::uint32_t), 64);
    const std::size_t slot_b = round_up(slot_raw + (std::size_t{1} << kRecentBits) * sizeof(Recent), kHugePage);
    const std::size_t vox_b = round_up(max_voxels * sizeof(Voxel), kHugePage);
    const std::size_t bytes = table_b + keys_b + slot_b + vox_b;
    // Over-map by one huge page to align the start (the kernel maps
    // huge pages only at 2 MB-aligned addresses).
    void* m = ::mmap(nullptr, bytes + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) {
      n = 0;  // out of memory: a grid that holds nothing (insert fails)
      max_voxels = 0;
    } else {
      mem_ = m;
      mem_bytes_ = bytes + kHugePage;
      const auto base = reinterpret_cast<std::uintptr_t>(m);
      char* p = reinterpret_cast<char*>(round_up(base, kHugePage));
#ifdef MADV_HUGEPAGE
      ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
      table_ = reinterpret_cast<std::uint32_t*>(p);
      keys_ = reinterpret_cast<std::uint64_t*>(p + table_b);
      slot_of_ = reinterpret_cast<std::uint32_t*>(p + table_b + keys_b);
      recent_ = reinterpret_cast<Recent*>(p + table_b + keys_b + slot_raw);
      voxels_ = reinterpret_cast<Voxel*>(p + table_b + keys_b + slot_b);
    }
    nslots_ = n;
    max_voxels_ = max_voxels;
    size_ = 0;
  }
  mask_ = n == 0 ? 0 : static_cast<std::uint32_t>(n - 1);
  voxel_ = voxel_mm;
  inv_ = 1.f / voxel_mm;
  clear();
}

void VoxelGrid::clear() {
  for (std::size_t i = 0; i < size_; ++i) table_[slot_of_[i]] = 0;
  if (recent_ && size_ > 0)
    std::memset(static_cast<void*>(recent_), 0, (std::size_t{1} << kRecentBits) * sizeof(Recent));
  size_ = 0;
  last_key_ = 0;
  last_voxel_ = kNone;
}

bool VoxelGrid::merge(const VoxelGrid& other) {
  bool ok = true;
  for (std::size_t i = 0; i < other.size_; ++i) {
    const std::uint64_t k = other.keys_[i];
    const Cell c = other.cell_at(static_cast<std::uint32_t>(i));
    const std::uint32_t v = find_or_add(k, c.x, c.y, c.z);
    if (v == kNone) {
      ok = false;
      continue;
    }
    const Voxel& o = other.voxels_[i];
    Voxel& e = voxels_[v];
    e.sx += o.sx;
    e.sy += o.sy;
    e.sz += o.sz;
    e.n += o.n;
  }
  last_key_ = 0;
  last_voxel_ = kNone;
  return ok;
}

std::size_t VoxelGrid::centroids(PointCloud& out) const {
  std::size_t added = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    const Voxel& e = voxels_[i];
    const float inv = 1.f / static_cast<float>(e.n);
    if (!out.push_back(Point(e.sx * inv, e.sy * inv, e.sz * inv))) break;
    ++added;
  }
  return added;
}

}  // namespace ovicut::cloud
