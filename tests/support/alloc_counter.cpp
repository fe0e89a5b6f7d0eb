#include "alloc_counter.hpp"

#include <atomic>

namespace {
std::atomic<bool> g_armed{false};
std::atomic<std::size_t> g_count{0};
std::atomic<std::size_t> g_bytes{0};
thread_local bool t_armed = false;
}  // namespace

// Called on every counted allocation: a place for a debugger's breakpoint
// (gdb -ex 'break ovicut_alloc_counted') to show who allocated.
extern "C" __attribute__((noinline)) void ovicut_alloc_counted(std::size_t n) { asm volatile("" : : "r"(n)); }

namespace {
[[maybe_unused]] void note(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed) || t_armed) {
    ovicut_alloc_counted(n);
    g_count.fetch_add(1, std::memory_order_relaxed);
    g_bytes.fetch_add(n, std::memory_order_relaxed);
  }
}
}  // namespace

#ifndef OVICUT_SANITIZED
extern "C" {
void* __libc_malloc(std::size_t);               // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t, std::size_t);  // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void*, std::size_t);       // NOLINT(bugprone-reserved-identifier)
void __libc_free(void*);                        // NOLINT(bugprone-reserved-identifier)

void* malloc(std::size_t n) {
  note(n);
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note(a * b);
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note(n);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace ovicut::test {
bool AllocCounter::available() {
#ifdef OVICUT_SANITIZED
  return false;
#else
  return true;
#endif
}
void AllocCounter::arm() { g_armed.store(true); }
void AllocCounter::disarm() { g_armed.store(false); }
void AllocCounter::arm_this_thread() { t_armed = true; }
void AllocCounter::disarm_this_thread() { t_armed = false; }
std::size_t AllocCounter::allocations() { return g_count.load(); }
std::size_t AllocCounter::bytes() { return g_bytes.load(); }
void AllocCounter::reset() {
  g_count.store(0);
  g_bytes.store(0);
}
}  // namespace ovicut::test
