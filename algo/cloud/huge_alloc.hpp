#pragma once
// HugePageAllocator: a std::allocator for the large buffers of the point
// pipeline (clouds, scan file bytes). Blocks of 1 MB or more are anonymous
// mappings advised for transparent huge pages (MADV_HUGEPAGE), 2 MB aligned,
// so that filling a multi-megabyte buffer for the first time costs a few
// 2 MB page faults instead of one fault per 4 KB page (on a virtual machine
// a fault costs microseconds: thousands of them were a good part of a
// `ovicut plan` run). Smaller blocks come from malloc. Pages are still
// faulted in only when touched, so reserved but unused capacity costs no
// memory. Stateless: any two instances compare equal.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace ovicut::cloud {

namespace detail {
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kHugeThreshold = std::size_t{1} << 20;
inline std::size_t huge_round(std::size_t n) { return (n + kHugePage - 1) / kHugePage * kHugePage; }

inline void* huge_map(std::size_t bytes) {
  const std::size_t len = huge_round(bytes);
  void* m = ::mmap(nullptr, len + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (m == MAP_FAILED) return nullptr;
  // Keep the 2 MB-aligned part of the over-sized mapping, unmap the rest.
  const auto base = reinterpret_cast<std::uintptr_t>(m);
  const std::uintptr_t start = (base + kHugePage - 1) / kHugePage * kHugePage;
  if (start > base) ::munmap(m, start - base);
  const std::uintptr_t tail = base + len + kHugePage - (start + len);
  if (tail > 0) ::munmap(reinterpret_cast<void*>(start + len), tail);
  void* p = reinterpret_cast<void*>(start);
#ifdef MADV_HUGEPAGE
  ::madvise(p, len, MADV_HUGEPAGE);
#endif
  return p;
}
inline void huge_unmap(void* p, std::size_t bytes) { ::munmap(p, huge_round(bytes)); }
}  // namespace detail

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void* p = bytes >= detail::kHugeThreshold ? detail::huge_map(bytes) : std::malloc(bytes == 0 ? 1 : bytes);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= detail::kHugeThreshold)
      detail::huge_unmap(p, bytes);
    else
      std::free(p);
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace ovicut::cloud
