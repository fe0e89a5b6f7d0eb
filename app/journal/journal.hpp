#pragma once
// Journal: the carcass journal file (docs/services.md). The control cycle
// appends fixed-size records; a writer thread formats them into lines (CRC-32
// per line, journal_format.hpp), writes them, and fsyncs on request.
//
// Threads and real time:
// - open() and close() run at start-up / shut-down (they allocate, block,
//   may fail). open() creates the file (mode 0640) or appends to it; if the
//   file's last line was cut short by a crash it first ends it with '\n' so
//   the next record starts on a line of its own (the cut line stays and is
//   skipped on reading).
// - append() and request_sync() are for the control cycle: no allocation, no
//   lock, no system call (clock_gettime via the vDSO only when wall_ns is 0).
//   They must be called from one thread at a time (single producer; see
//   spsc_ring.hpp). append() returns false, and counts dropped(), when the
//   queue is full or the journal is not open.
// - request_sync(): every record appended before the call is written and
//   fsync'd by the writer as soon as it wakes (it polls every ~2 ms when
//   idle); the cycle never waits. The controller calls it at every phase
//   change and on every alarm.
// - A write error (disk full, I/O error) is counted in write_errors() and the
//   batch is lost; the writer never blocks the cycle and never retries
//   without bound.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "app/journal/journal_format.hpp"
#include "app/journal/journal_record.hpp"
#include "app/support/spsc_ring.hpp"

namespace ovicut::app {

// A reader of the journal's records on the writer thread, never on the
// cycle's (the MQTT publisher's outbox, app/mqtt): on_record() for each
// record as it is written, on_synced() after each fsync of the journal. It
// may allocate and write files; it must not wait for the network.
class JournalTap {
 public:
  virtual ~JournalTap() = default;
  virtual void on_record(const JournalRecord& r) = 0;
  virtual void on_synced() = 0;
};

class Journal {
 public:
  explicit Journal(std::string path, std::size_t queue_capacity = 4096);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Name tables used when formatting (static storage); call before open().
  void set_names(const JournalNames& names) { names_ = names; }
  // The tap (or none) told every record on the writer thread; call before open().
  void set_tap(JournalTap* tap) { tap_ = tap; }

  // Opens (creating if needed) and starts the writer. On failure returns false
  // with "PATH: what" in *error (if non-null).
  bool open(std::string* error);
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  bool append(const JournalRecord& r);
  void request_sync();

  // Blocks (not for the cycle) until every sync requested before the call is
  // done, or timeout; true if done. For shut-down and tests.
  bool wait_synced(std::chrono::milliseconds timeout);

  // Drains the queue, fsyncs, stops the writer and closes the file. Idempotent.
  void close();

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t syncs() const { return syncs_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t write_errors() const { return write_errors_.load(std::memory_order_relaxed); }

 private:
  void writer_loop();
  bool drain();  // true if anything was written
  void flush_buffer();
  void do_sync();

  std::string path_;
  JournalNames names_{};
  JournalTap* tap_ = nullptr;
  SpscRing<JournalRecord> ring_;
  std::unique_ptr<char[]> buf_;  // the writer's output batch
  std::size_t buf_used_ = 0;
  int fd_ = -1;
  std::thread writer_;
  std::atomic<bool> accepting_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sync_requested_{0};
  std::atomic<std::uint64_t> sync_done_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> syncs_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::mutex sync_mu_;
  std::condition_variable sync_cv_;
};

}  // namespace ovicut::app
