#include "algo/cloud/voxel_grid.hpp"

namespace ovicut::cloud {

void VoxelGrid::reserve(std::size_t max_voxels, float voxel_mm) {
  std::size_t n = 64;
  while (n < 2 * max_voxels) n *= 2;
  if (nslots_ != n) {
    slots_.reset(static_cast<Slot*>(std::calloc(n, sizeof(Slot))));
    if (!slots_) n = 0;  // out of memory: a grid that holds nothing (insert fails)
    nslots_ = n;
  }
  used_.reserve(max_voxels);
  used_.clear();
  max_voxels_ = n == 0 ? 0 : max_voxels;
  mask_ = n == 0 ? 0 : static_cast<std::uint32_t>(n - 1);
  voxel_ = voxel_mm;
  inv_ = 1.f / voxel_mm;
  clear();
}

void VoxelGrid::clear() {
  for (std::uint32_t s : used_) slots_[s] = Slot{};
  used_.clear();
}

std::uint32_t VoxelGrid::find(Cell c) const {
  if (nslots_ == 0) return kNone;
  const std::uint64_t k = key_of(c.x, c.y, c.z);
  std::uint32_t s = home(c.x, c.y, c.z);
  for (;;) {
    const Slot& e = slots_[s];
    if (e.key == k) return s;
    if (e.key == kEmpty) return kNone;
    s = (s + 1) & mask_;
  }
}

bool VoxelGrid::merge(const VoxelGrid& other) {
  bool ok = true;
  for (std::uint32_t os : other.used_) {
    const Slot& o = other.slots_[os];
    const std::uint64_t k = o.key - 1;
    const auto x = static_cast<std::uint32_t>(k >> 42);
    const auto y = static_cast<std::uint32_t>((k >> 21) & 0x1fffffu);
    const auto z = static_cast<std::uint32_t>(k & 0x1fffffu);
    const std::uint32_t s = find_or_add(x, y, z);
    if (s == kNone) {
      ok = false;
      continue;
    }
    Slot& e = slots_[s];
    e.sx += o.sx;
    e.sy += o.sy;
    e.sz += o.sz;
    e.n += o.n;
  }
  return ok;
}

std::size_t VoxelGrid::centroids(PointCloud& out) const {
  std::size_t added = 0;
  for (std::uint32_t s : used_) {
    const Slot& e = slots_[s];
    const float inv = 1.f / static_cast<float>(e.n);
    if (!out.push_back(Point(e.sx * inv, e.sy * inv, e.sz * inv))) break;
    ++added;
  }
  return added;
}

}  // namespace ovicut::cloud
