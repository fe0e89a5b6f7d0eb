#pragma once
// StatusFileWriter: a thread that rewrites the status file from the latest
// published snapshot every `period` (default 200 ms), atomically: the JSON
// (status_json.hpp) goes to PATH.tmp, then rename(2) replaces PATH, so a
// reader sees the old file or the new one, never a part. The loop allocates
// nothing (fixed buffer, paths built at construction). No fsync: the file is
// live state (it belongs in /run), not a record; the journal is the record.
//
// Nothing is written until the cycle has published once. stop() writes the
// last snapshot once more and joins; the file stays (with its pid, so
// `ovicut status` can tell the controller has gone).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "app/status/status_publisher.hpp"

namespace ovicut::app {

class StatusFileWriter {
 public:
  StatusFileWriter(const StatusPublisher& source, std::string path,
                   std::chrono::milliseconds period = std::chrono::milliseconds(200));
  ~StatusFileWriter();
  StatusFileWriter(const StatusFileWriter&) = delete;
  StatusFileWriter& operator=(const StatusFileWriter&) = delete;

  // Checks PATH.tmp can be created (its folder exists and is writable) and
  // starts the thread. False with "PATH: what" in *error otherwise.
  bool start(std::string* error);
  // Prompt: wakes the thread, writes once more, joins. Idempotent.
  void stop();

  // One rewrite now, on the caller's thread (the thread's loop body; public
  // for tests). False if nothing was published yet or a system call failed.
  bool write_once();

  [[nodiscard]] std::uint64_t writes() const { return writes_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t errors() const { return errors_.load(std::memory_order_relaxed); }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void loop();

  const StatusPublisher& source_;
  std::string path_;
  std::string tmp_path_;
  std::chrono::milliseconds period_;
  std::unique_ptr<char[]> buf_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::atomic<std::uint64_t> writes_{0};
  std::atomic<std::uint64_t> errors_{0};
};

}  // namespace ovicut::app
