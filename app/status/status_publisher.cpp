#include "app/status/status_publisher.hpp"

#include <cstddef>
#include <cstring>
#include <thread>

namespace ovicut::app {
namespace {
constexpr int kReadTries = 1000;
}

void StatusPublisher::publish(const StatusSnapshot& s) {
  std::uint64_t w[kWords] = {};
  std::memcpy(w, &s, sizeof s);
  const std::uint64_t seq = seq_.load(std::memory_order_relaxed);
  // sequence lives inside the words: patch it in the local copy.
  const std::uint64_t count = seq / 2 + 1;
  std::memcpy(reinterpret_cast<char*>(w) + offsetof(StatusSnapshot, sequence), &count, sizeof count);
  // No fences (TSan does not model them): each word is a release store, so a
  // reader that sees any new word also sees the odd sequence stored before it.
  seq_.store(seq + 1, std::memory_order_relaxed);
  for (std::size_t i = 0; i < kWords; ++i) words_[i].store(w[i], std::memory_order_release);
  seq_.store(seq + 2, std::memory_order_release);
}

bool StatusPublisher::read(StatusSnapshot& out) const {
  std::uint64_t w[kWords];
  for (int t = 0; t < kReadTries; ++t) {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if (s1 == 0) return false;
    if (s1 & 1U) {
      std::this_thread::yield();
      continue;
    }
    // Acquire loads: the second sequence load cannot move before them.
    for (std::size_t i = 0; i < kWords; ++i) w[i] = words_[i].load(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) == s1) {
      std::memcpy(&out, w, sizeof out);
      return true;
    }
  }
  return false;
}

}  // namespace ovicut::app
