#include "drivers/scanner_link/scanner_link.hpp"

#include <algorithm>
#include <cstdio>

#include "drivers/scanner_link/scanner_wire.hpp"

namespace ovicut::drivers {
namespace {

namespace wire = scanner_wire;
using hal::Nanos;
using hal::ScanState;
using hal::StreamIo;
static_assert(sizeof(cloud::Point) == wire::kPointBytes, "a cloud point is 3 packed float32");
constexpr Nanos kConnectTimeout = hal::ms_to_ns(1000);
constexpr Nanos kIdleWait = hal::ms_to_ns(100);

}  // namespace

ScannerLinkOptions ScannerLinkOptions::from_config(const config::ScannerConfig& cfg) {
  ScannerLinkOptions o;
  o.host = cfg.host;
  o.port = static_cast<std::uint16_t>(cfg.port);
  o.timeout = hal::ms_to_ns(cfg.trigger_timeout_ms);
  return o;
}
const char* to_string(ScanError e) {
  switch (e) {
    case ScanError::None:
      return "none";
    case ScanError::Timeout:
      return "timeout";
    case ScanError::Disconnected:
      return "disconnected";
    case ScanError::Protocol:
      return "protocol error";
    case ScanError::Capacity:
      return "more points than the buffer holds";
    case ScanError::Bridge:
      return "error reply";
    case ScanError::BadPose:
      return "target pose not rigid";
  }
  return "?";
}

ScannerLink::ScannerLink(const ScannerLinkOptions& options, const hal::Clock& clock)
    : opt_(options), clock_(clock), stream_(clock), delay_(options.reconnect_min) {}

Expected<void, DriverError> ScannerLink::configure() {
  if (thread_.joinable()) return {};
  if (opt_.timeout <= 0 || opt_.reconnect_min <= 0 || opt_.reconnect_max < opt_.reconnect_min)
    return unexpected(DriverError::make(DriverErrorCode::BadSetting,
                                        "scanner: trigger_timeout_ms and the reconnect delays must be > 0"));
  if (auto r = stream_.open(); !r)
    return unexpected(
        DriverError::make(DriverErrorCode::Bus, "scanner link: %s: errno %d", r.error().what, r.error().err));
  thread_ = std::thread([this] { run(); });
  return {};
}

ScannerLink::~ScannerLink() {
  stream_.request_quit();
  if (thread_.joinable()) thread_.join();
}

bool ScannerLink::start_job(Job job, cloud::PointCloud* out) {
  if (!thread_.joinable() || state_.load(std::memory_order_acquire) != ScanState::Idle) return false;
  if (out != nullptr) out->clear();  // keeps the capacity
  out_ = out;
  kind_ = job;
  ++seq_;
  error_.store(ScanError::None, std::memory_order_relaxed);
  state_.store(ScanState::Busy, std::memory_order_release);
  job_.store(true, std::memory_order_release);
  stream_.wake();  // eventfd, non-blocking: never waits
  return true;
}

bool ScannerLink::trigger(cloud::PointCloud& out) { return start_job(Job::Scan, &out); }
bool ScannerLink::trigger_target() { return start_job(Job::Target, nullptr); }

void ScannerLink::acknowledge() {
  const ScanState s = state_.load(std::memory_order_acquire);
  if (s == ScanState::Ready || s == ScanState::Failed) state_.store(ScanState::Idle, std::memory_order_release);
}

// ---- I/O thread -----------------------------------------------------------------

void ScannerLink::run() {
  while (!stream_.quitting()) {
    Nanos now = clock_.now();
    if (!stream_.is_open() && now >= next_attempt_) {
      try_connect(now + std::min(kConnectTimeout, opt_.timeout));
      now = clock_.now();
    }
    if (job_.exchange(false, std::memory_order_acq_rel)) {
      do_job(now + opt_.timeout);
      continue;
    }
    // Idle: wait for a job, the next connection attempt, or the bridge.
    Nanos until = now + kIdleWait;
    if (!stream_.is_open()) until = std::min(until, std::max(next_attempt_, now));
    // Nothing is due from the bridge while no request is out: it closed, or
    // it sent unsolicited bytes. Either way the stream is not to be trusted.
    if (stream_.wait_idle(until)) reset_connection();
  }
}

void ScannerLink::finish(ScanError e) {
  error_.store(e, std::memory_order_release);
  state_.store(e == ScanError::None ? ScanState::Ready : ScanState::Failed, std::memory_order_release);
}

void ScannerLink::do_job(Nanos deadline) {
  // The link first: the bridge may be coming back.
  while (!stream_.is_open()) {
    const Nanos now = clock_.now();
    if (now >= deadline) return finish(ScanError::Disconnected);
    if (now >= next_attempt_) {
      try_connect(std::min(deadline, now + kConnectTimeout));
    } else if (!stream_.wait_until(std::min(next_attempt_, deadline))) {
      return finish(ScanError::Disconnected);
    }
  }
  const bool scan = kind_ == Job::Scan;
  std::array<char, 32> line{};
  const int len = std::snprintf(line.data(), line.size(), "%s %u\n", scan ? "SCAN" : "TARGET", seq_);
  const auto io_fail = [this](StreamIo r) {
    reset_connection();
    finish(r == StreamIo::Timeout ? ScanError::Timeout : ScanError::Disconnected);
  };
  const auto protocol_fail = [this] {
    reset_connection();
    finish(ScanError::Protocol);
  };
  if (StreamIo r = stream_.write_all(line.data(), static_cast<std::size_t>(len), deadline); r != StreamIo::Ok)
    return io_fail(r);

  std::array<unsigned char, wire::kHeaderBytes> h{};
  if (StreamIo r = stream_.read_exact(h.data(), h.size(), deadline); r != StreamIo::Ok) return io_fail(r);
  const wire::ReplyHeader hdr = wire::decode_header(h.data());
  const std::size_t bytes = hdr.length;
  switch (wire::judge(hdr, seq_, scan)) {
    case wire::Verdict::Protocol:
      return protocol_fail();
    case wire::Verdict::Error: {
      const std::size_t keep = std::min(bytes, kMaxErrorText);
      error_text_.fill('\0');
      if (StreamIo r = stream_.read_exact(error_text_.data(), keep, deadline); r != StreamIo::Ok) return io_fail(r);
      if (StreamIo r = stream_.discard(bytes - keep, deadline); r != StreamIo::Ok) return io_fail(r);
      return finish(ScanError::Bridge);
    }
    case wire::Verdict::Cloud: {
      const std::size_t n = bytes / wire::kPointBytes;
      const std::size_t take = std::min(n, out_->capacity());
      (void)out_->resize(take);  // within the capacity: no allocation
      if (StreamIo r = stream_.read_exact(out_->data(), take * wire::kPointBytes, deadline); r != StreamIo::Ok) {
        out_->clear();
        return io_fail(r);
      }
      if (StreamIo r = stream_.discard((n - take) * wire::kPointBytes, deadline); r != StreamIo::Ok) return io_fail(r);
      delay_ = opt_.reconnect_min;
      return finish(n > take ? ScanError::Capacity : ScanError::None);
    }
    case wire::Verdict::Target:
      break;
  }
  std::array<unsigned char, wire::kTargetBytes> m{};
  if (StreamIo r = stream_.read_exact(m.data(), m.size(), deadline); r != StreamIo::Ok) return io_fail(r);
  delay_ = opt_.reconnect_min;
  const std::optional<Pose> P = wire::decode_target(m.data());
  if (!P) return finish(ScanError::BadPose);
  target_ = *P;
  finish(ScanError::None);
}

void ScannerLink::try_connect(Nanos deadline) {
  if (!stream_.connect(opt_.host, opt_.port, deadline)) return enter_backoff();
  connects_.fetch_add(1, std::memory_order_relaxed);
  connected_.store(true, std::memory_order_release);
}

void ScannerLink::enter_backoff() {
  next_attempt_ = clock_.now() + delay_;
  delay_ = std::min(delay_ * 2, opt_.reconnect_max);
}

void ScannerLink::reset_connection() {
  stream_.close();
  connected_.store(false, std::memory_order_release);
  resets_.fetch_add(1, std::memory_order_relaxed);
  enter_backoff();
}

}  // namespace ovicut::drivers
