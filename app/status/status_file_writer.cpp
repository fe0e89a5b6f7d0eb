#include "app/status/status_file_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "app/status/status_json.hpp"

namespace ovicut::app {
namespace {
std::int64_t wall_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

StatusFileWriter::StatusFileWriter(const StatusPublisher& source, std::string path, std::chrono::milliseconds period)
    : source_(source),
      path_(std::move(path)),
      tmp_path_(path_ + ".tmp"),
      period_(period.count() > 0 ? period : std::chrono::milliseconds(200)),
      buf_(std::make_unique<char[]>(kStatusJsonMax)) {}

StatusFileWriter::~StatusFileWriter() { stop(); }

bool StatusFileWriter::start(std::string* error) {
  if (thread_.joinable()) return true;
  const int fd = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (error) *error = path_ + ": cannot write the status file: " + std::strerror(errno);
    return false;
  }
  ::close(fd);
  ::unlink(tmp_path_.c_str());
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = false;
  }
  thread_ = std::thread([this] { loop(); });
  return true;
}

void StatusFileWriter::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

bool StatusFileWriter::write_once() {
  StatusSnapshot s;
  if (!source_.read(s)) return false;
  StatusMeta m;
  m.pid = static_cast<std::int64_t>(::getpid());
  m.written_wall_ns = wall_now_ns();
  m.period_ms = static_cast<std::int64_t>(period_.count());
  const std::size_t n = format_status_json(s, m, buf_.get(), kStatusJsonMax);
  const int fd = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  bool ok = fd >= 0 && n > 0;
  if (fd >= 0) {
    std::size_t off = 0;
    for (int tries = 0; ok && off < n && tries < 8; ++tries) {
      const ssize_t w = ::write(fd, buf_.get() + off, n - off);
      if (w > 0)
        off += static_cast<std::size_t>(w);
      else if (w < 0 && errno != EINTR)
        ok = false;
    }
    ok = ok && off == n;
    if (::close(fd) != 0) ok = false;
  }
  if (ok) ok = ::rename(tmp_path_.c_str(), path_.c_str()) == 0;
  if (ok)
    writes_.fetch_add(1, std::memory_order_relaxed);
  else
    errors_.fetch_add(1, std::memory_order_relaxed);
  return ok;
}

void StatusFileWriter::loop() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!stop_) {
    lk.unlock();
    write_once();
    lk.lock();
    cv_.wait_for(lk, period_, [this] { return stop_; });
  }
  lk.unlock();
  write_once();
}

}  // namespace ovicut::app
