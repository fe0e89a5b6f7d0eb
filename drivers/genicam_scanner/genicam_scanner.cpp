#include "drivers/genicam_scanner/genicam_scanner.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace ovicut::drivers {

const char* to_string(GenicamError e) {
  switch (e) {
    case GenicamError::None:
      return "none";
    case GenicamError::Timeout:
      return "frame timeout";
    case GenicamError::Incomplete:
      return "incomplete frame";
    case GenicamError::Lost:
      return "camera lost";
    case GenicamError::NotFound:
      return "camera not found";
    case GenicamError::OpenFailed:
      return "camera cannot be opened";
    case GenicamError::Frame:
      return "frame refused";
    case GenicamError::Capacity:
      return "capacity";
    case GenicamError::Unsupported:
      return "target measurement not supported";
  }
  return "?";
}

namespace {
GenicamError from_fault(hal::CameraFault f) {
  switch (f) {
    case hal::CameraFault::NotFound:
      return GenicamError::NotFound;
    case hal::CameraFault::OpenFailed:
      return GenicamError::OpenFailed;
    case hal::CameraFault::Incomplete:
      return GenicamError::Incomplete;
    case hal::CameraFault::Lost:
      return GenicamError::Lost;
    case hal::CameraFault::None:
      break;
  }
  return GenicamError::None;
}
}  // namespace

GenicamScanner::GenicamScanner(hal::Camera3d& camera, const hal::Clock& clock, GenicamScannerOptions options)
    : camera_(camera), clock_(clock), opt_(options), delay_(options.reconnect_min) {}

GenicamScanner::~GenicamScanner() {
  stop_thread();
  camera_.close();
}

Expected<void, DriverError> GenicamScanner::configure() {
  if (opt_.frame_timeout <= 0)
    return unexpected(DriverError::make(DriverErrorCode::BadSetting, "scanner.trigger_timeout_ms: must be > 0"));
  if (opt_.reconnect_min <= 0 || opt_.reconnect_max < opt_.reconnect_min)
    return unexpected(
        DriverError::make(DriverErrorCode::BadSetting, "scanner (genicam): reconnect delays must be 0 < min <= max"));
  if (opt_.wait_slice <= 0 || opt_.period <= 0)
    return unexpected(DriverError::make(DriverErrorCode::BadSetting, "scanner (genicam): step period must be > 0"));
  if (opt_.frame_retries < 0)
    return unexpected(DriverError::make(DriverErrorCode::BadSetting, "scanner.frame_retries: must be >= 0"));
  delay_ = opt_.reconnect_min;
  return {};
}

bool GenicamScanner::trigger(cloud::PointCloud& out) {
  if (state_.load(std::memory_order_acquire) != hal::ScanState::Idle || job_.load()) return false;
  out.clear();
  out_ = &out;
  target_job_ = false;
  state_.store(hal::ScanState::Busy, std::memory_order_release);
  job_.store(true, std::memory_order_release);
  return true;
}

bool GenicamScanner::trigger_target() {
  if (state_.load(std::memory_order_acquire) != hal::ScanState::Idle || job_.load()) return false;
  out_ = nullptr;
  target_job_ = true;
  state_.store(hal::ScanState::Busy, std::memory_order_release);
  job_.store(true, std::memory_order_release);
  return true;
}

void GenicamScanner::acknowledge() {
  const auto s = state_.load(std::memory_order_acquire);
  if (s == hal::ScanState::Ready || s == hal::ScanState::Failed) state_.store(hal::ScanState::Idle);
}

void GenicamScanner::finish(GenicamError e, const char* why) {
  std::snprintf(reason_.data(), reason_.size(), "%s%s%s", to_string(e), why[0] ? ": " : "", why);
  error_.store(e, std::memory_order_release);
  deadline_ = -1;
  if (e == GenicamError::None) {
    scans_.fetch_add(1, std::memory_order_relaxed);
  } else {
    failed_.fetch_add(1, std::memory_order_relaxed);
  }
  job_.store(false, std::memory_order_release);
  state_.store(e == GenicamError::None ? hal::ScanState::Ready : hal::ScanState::Failed, std::memory_order_release);
}

void GenicamScanner::close_and_back_off(hal::Nanos now) {
  camera_.close();
  phase_ = Phase::Closed;
  connected_.store(false, std::memory_order_release);
  next_attempt_ = now + delay_;
  delay_ = std::min(delay_ * 2, opt_.reconnect_max);
}

void GenicamScanner::try_open(hal::Nanos now) {
  if (now < next_attempt_) return;
  auto r = camera_.open();
  if (r) {
    params_ = *r;
    phase_ = Phase::Open;
    delay_ = opt_.reconnect_min;
    connected_.store(true, std::memory_order_release);
    return;
  }
  open_error_ = from_fault(r.error());
  close_and_back_off(clock_.now());
}

void GenicamScanner::step(hal::Nanos now) {
  const bool job = job_.load(std::memory_order_acquire);
  if (job && deadline_ < 0) {
    deadline_ = now + opt_.frame_timeout;
    retries_left_ = opt_.frame_retries;
  }
  if (job && target_job_) {
    finish(GenicamError::Unsupported, "a GenICam 3D camera does not measure the calibration target");
  } else if (phase_ != Phase::Closed && camera_.lost()) {
    if (job) finish(GenicamError::Lost, "control channel lost (no heartbeat answer)");
    close_and_back_off(now);
  } else if (phase_ == Phase::Closed) {
    try_open(now);
    if (job && phase_ == Phase::Closed && now >= deadline_) finish(open_error_, camera_.detail());
  } else if (phase_ == Phase::Open && job) {
    const auto f = camera_.trigger();
    if (f != hal::CameraFault::None) {
      finish(from_fault(f), camera_.detail());
      close_and_back_off(now);
    } else {
      phase_ = Phase::Armed;
      deadline_ = now + opt_.frame_timeout;  // the frame's own timeout, from the software trigger
    }
  } else if (phase_ == Phase::Armed) {
    step_armed(now);
  } else if (phase_ == Phase::Open) {  // idle: a stray frame is dropped
    scan3d::FrameView v;
    bool got = false;
    (void)camera_.wait_frame(0, v, got);
    camera_.release_frame();
  }
  const auto c = camera_.counters();
  frames_.store(c.frames, std::memory_order_relaxed);
  failed_frames_.store(c.failed_frames, std::memory_order_relaxed);
  resent_.store(c.resent_packets, std::memory_order_relaxed);
  missing_.store(c.missing_packets, std::memory_order_relaxed);
  opens_.store(c.opens, std::memory_order_relaxed);
}

void GenicamScanner::step_armed(hal::Nanos now) {
  scan3d::FrameView v;
  bool got = false;
  const auto f = camera_.wait_frame(opt_.wait_slice, v, got);
  if (f != hal::CameraFault::None) {
    phase_ = Phase::Open;
    if (f == hal::CameraFault::Incomplete && retries_left_ > 0) {
      --retries_left_;  // the next step triggers again; that frame has its own timeout
      retried_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    finish(from_fault(f), camera_.detail());
    // Lost: the session is gone. Incomplete 1 + frame_retries times in a
    // row: the stream, not the odd packet, is at fault; a new one is opened.
    if (f == hal::CameraFault::Lost || f == hal::CameraFault::Incomplete) close_and_back_off(now);
    return;
  }
  if (got) {
    const auto r = scan3d::convert_frame(v, params_, *out_);
    camera_.release_frame();
    phase_ = Phase::Open;
    if (r) {
      finish(GenicamError::None, "");
    } else {
      finish(r.error() == scan3d::FrameError::Capacity ? GenicamError::Capacity : GenicamError::Frame,
             scan3d::to_string(r.error()));
    }
    return;
  }
  if (clock_.now() >= deadline_) {
    // The scan fails first: closing a camera that vanished waits on GVCP's retries.
    finish(GenicamError::Timeout, "no frame within the trigger timeout; camera closed, reconnecting");
    close_and_back_off(now);
  }
}

GenicamStatus GenicamScanner::status() const {
  GenicamStatus s;
  s.connected = connected();
  s.last_error = last_error();
  s.scans = scans_.load(std::memory_order_relaxed);
  s.failed_scans = failed_.load(std::memory_order_relaxed);
  s.retried_frames = retried_.load(std::memory_order_relaxed);
  s.camera.frames = frames_.load(std::memory_order_relaxed);
  s.camera.failed_frames = failed_frames_.load(std::memory_order_relaxed);
  s.camera.resent_packets = resent_.load(std::memory_order_relaxed);
  s.camera.missing_packets = missing_.load(std::memory_order_relaxed);
  s.camera.opens = opens_.load(std::memory_order_relaxed);
  return s;
}

void GenicamScanner::start_thread() {
  if (thread_.joinable()) return;
  quit_.store(false);
  thread_ = std::thread([this] {
    while (!quit_.load(std::memory_order_acquire)) {
      const hal::Nanos t = clock_.now();
      step(t);
      const hal::Nanos left = t + opt_.period - clock_.now();
      if (left > 0 && phase_ != Phase::Armed) {  // Armed waits inside wait_frame
        timespec ts{0, static_cast<long>(left)};
        nanosleep(&ts, nullptr);
      }
    }
  });
}

void GenicamScanner::stop_thread() {
  quit_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

}  // namespace ovicut::drivers
