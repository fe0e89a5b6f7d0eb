#pragma once
// SpscRing<T>: a bounded lock-free queue from exactly one producer thread to
// exactly one consumer thread (the journal's cycle -> writer, the control
// channel's server -> cycle and cycle -> server).
//
// Contract:
// - Storage is reserved once, at construction (capacity rounded up to a power
//   of two, at least 2); push and pop never allocate, never block and make no
//   system call, so the control cycle may call them.
// - push() returns false when the ring is full (back-pressure is a normal
//   result; the caller counts it), pop() returns false when it is empty.
// - One producer and one consumer at a time; a second producer is a data race.
//   Handing the producer role to another thread needs a happens-before edge
//   (e.g. thread start or join).
// - T must be trivially copyable: slots are plain copies.
#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace ovicut::app {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing holds plain records");

 public:
  explicit SpscRing(std::size_t capacity) : mask_(round_up(capacity) - 1), slots_(std::make_unique<T[]>(mask_ + 1)) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  [[nodiscard]] std::size_t capacity() const { return mask_ + 1; }

  bool push(const T& v) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_cache_ > mask_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ > mask_) return false;
    }
    slots_[h & mask_] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  bool pop(T& out) {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (t == head_cache_) return false;
    }
    out = slots_[t & mask_];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

  // Approximate (either side may be moving); for statistics only.
  [[nodiscard]] std::size_t size_approx() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static std::size_t round_up(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c <<= 1;
    return c;
  }

  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tail_cache_ = 0;                    // producer's view of tail_
  alignas(64) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cache_ = 0;                    // consumer's view of head_
};

}  // namespace ovicut::app
