#pragma once
// SeqLock<T>: one writer publishes a trivially copyable T, any number of
// readers take consistent copies; nobody ever blocks or waits on a lock.
// The payload is stored in relaxed atomic words, so the scheme is free of
// data races in the C++ memory model (and under ThreadSanitizer).
//
// - write(): single writer only (one thread at a time). Wait-free.
// - try_read(): lock-free; fails (returns false) if a write overlapped the
//   copy. read() retries a bounded number of times and reports failure
//   instead of spinning: a reader on the control cycle never waits.
// - sequence(): even, bumped by 2 per completed write.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace ovicut::drivers {

template <typename T>
class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  SeqLock() { write(T{}); }

  void write(const T& v) {
    std::array<std::uint64_t, kWords> buf{};
    std::memcpy(buf.data(), &v, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  bool try_read(T& out) const {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if (s1 & 1U) return false;
    std::array<std::uint64_t, kWords> buf{};
    for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != s1) return false;
    std::memcpy(static_cast<void*>(&out), buf.data(), sizeof(T));
    return true;
  }

  bool read(T& out, int attempts = 8) const {
    for (int i = 0; i < attempts; ++i)
      if (try_read(out)) return true;
    return false;
  }

  [[nodiscard]] std::uint64_t sequence() const { return seq_.load(std::memory_order_acquire); }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace ovicut::drivers
