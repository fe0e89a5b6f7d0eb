#include "app/journal/journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace ovicut::app {
namespace {
constexpr std::size_t kBatch = 64 * 1024;
constexpr auto kIdle = std::chrono::milliseconds(2);
constexpr int kMaxWriteTries = 16;

std::int64_t wall_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void fsync_parent_dir(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d >= 0) {
    ::fsync(d);
    ::close(d);
  }
}
}  // namespace

Journal::Journal(std::string path, std::size_t queue_capacity)
    : path_(std::move(path)), ring_(queue_capacity), buf_(std::make_unique<char[]>(kBatch)) {}

Journal::~Journal() { close(); }

bool Journal::open(std::string* error) {
  if (fd_ >= 0) return true;
  struct stat st {};
  const bool existed = ::stat(path_.c_str(), &st) == 0;
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0640);
  if (fd_ < 0) {
    if (error) *error = path_ + ": cannot open the journal: " + std::strerror(errno);
    return false;
  }
  if (::fstat(fd_, &st) == 0 && st.st_size > 0) {
    char last = '\n';
    if (::pread(fd_, &last, 1, st.st_size - 1) == 1 && last != '\n') {
      // A line cut short by a crash: end it so the next record stands alone.
      if (::write(fd_, "\n", 1) != 1) {
        if (error) *error = path_ + ": cannot write the journal: " + std::strerror(errno);
        ::close(fd_);
        fd_ = -1;
        return false;
      }
    }
  }
  if (!existed) fsync_parent_dir(path_);
  stop_.store(false);
  writer_ = std::thread([this] { writer_loop(); });
  accepting_.store(true, std::memory_order_release);
  return true;
}

bool Journal::append(const JournalRecord& r) {
  if (!accepting_.load(std::memory_order_acquire)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  bool ok = false;
  if (r.wall_ns == 0) {
    JournalRecord c = r;
    c.wall_ns = wall_now_ns();
    ok = ring_.push(c);
  } else {
    ok = ring_.push(r);
  }
  if (!ok) dropped_.fetch_add(1, std::memory_order_relaxed);
  return ok;
}

void Journal::request_sync() { sync_requested_.fetch_add(1, std::memory_order_acq_rel); }

bool Journal::wait_synced(std::chrono::milliseconds timeout) {
  const std::uint64_t want = sync_requested_.load(std::memory_order_acquire);
  std::unique_lock<std::mutex> lk(sync_mu_);
  return sync_cv_.wait_for(lk, timeout, [&] { return sync_done_.load(std::memory_order_acquire) >= want; });
}

void Journal::close() {
  if (fd_ < 0) return;
  accepting_.store(false, std::memory_order_release);
  stop_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  ::close(fd_);
  fd_ = -1;
}

void Journal::flush_buffer() {
  std::size_t off = 0;
  for (int tries = 0; off < buf_used_ && tries < kMaxWriteTries; ++tries) {
    const ssize_t n = ::write(fd_, buf_.get() + off, buf_used_ - off);
    if (n > 0) {
      off += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EINTR && errno != EAGAIN) {
      break;
    }
  }
  if (off < buf_used_) write_errors_.fetch_add(1, std::memory_order_relaxed);
  buf_used_ = 0;
}

bool Journal::drain() {
  bool any = false;
  JournalRecord r;
  while (ring_.pop(r)) {
    if (kBatch - buf_used_ < kJournalLineMax) flush_buffer();
    const std::size_t n = format_journal_line(r, names_, buf_.get() + buf_used_, kBatch - buf_used_);
    buf_used_ += n;
    if (tap_ != nullptr) tap_->on_record(r);
    written_.fetch_add(1, std::memory_order_relaxed);
    any = true;
  }
  if (buf_used_ > 0) flush_buffer();
  return any;
}

void Journal::do_sync() {
  if (::fsync(fd_) != 0) write_errors_.fetch_add(1, std::memory_order_relaxed);
  syncs_.fetch_add(1, std::memory_order_relaxed);
}

void Journal::writer_loop() {
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    const std::uint64_t want = sync_requested_.load(std::memory_order_acquire);
    const bool wrote = drain();
    const bool sync = want != sync_done_.load(std::memory_order_relaxed);
    if (sync || stopping) {
      do_sync();
      if (tap_ != nullptr) tap_->on_synced();
      {
        std::lock_guard<std::mutex> lk(sync_mu_);
        sync_done_.store(want, std::memory_order_release);
      }
      sync_cv_.notify_all();
    }
    if (stopping) return;
    if (!wrote && !sync) std::this_thread::sleep_for(kIdle);
  }
}

}  // namespace ovicut::app
