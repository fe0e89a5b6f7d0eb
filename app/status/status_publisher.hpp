#pragma once
// StatusPublisher: hands the latest StatusSnapshot from the control cycle to
// any number of reader threads (the status-file writer, the control server)
// through a seqlock.
//
// - publish(): one writer thread only (the cycle). Wait-free, no allocation,
//   no system call; it never waits for a reader.
// - read(): any thread; copies a consistent snapshot (retrying while a
//   publish is in progress, bounded). Returns false if nothing was published
//   yet or no consistent copy was obtained within the retry bound.
// The snapshot is held as atomic words (release stores, acquire loads: plain
// moves on x86), so the seqlock is free of data races in the C++ memory model
// and checkable by TSan (no fences).
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "app/status/status_snapshot.hpp"

namespace ovicut::app {

class StatusPublisher {
 public:
  StatusPublisher() = default;
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;

  // Publishes s; the stored copy's `sequence` is set to the publish count.
  void publish(const StatusSnapshot& s);
  bool read(StatusSnapshot& out) const;
  [[nodiscard]] std::uint64_t published() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(StatusSnapshot) + 7) / 8;
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> words_[kWords] = {};
};

}  // namespace ovicut::app
