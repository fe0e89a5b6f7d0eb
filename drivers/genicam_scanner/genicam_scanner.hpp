#pragma once
// GenicamScanner: hal::Scanner on a GenICam 3D camera (hal::Camera3d; on a
// real cell hal::AravisCamera over GigE Vision), docs/scanner-link.md.
//
// Lifecycle (the drivers' split): the constructor does no I/O and cannot
// fail; configure() checks the options and returns why they are refused;
// step(now) advances the state machine. On a real cell start_thread() runs
// step every `period` on the driver's own thread, because every camera call
// may block on the network; the control cycle only calls trigger(), poll()
// and acknowledge(), which touch atomics and never block or allocate.
// Tests call step(now) by hand with their own clock and a fake camera.
//
// States: Closed (open attempt due at next_attempt_) -> Open (idle) ->
// Armed (triggered, waiting for the frame until the job's deadline).
// - A trigger while Closed waits for the connection within `frame_timeout`
//   of the moment step() first saw it; then Failed (the camera's reason).
//   Once the software trigger is sent, the frame has `frame_timeout` of its
//   own (an open that took most of the first wait does not eat it).
// - Armed: a complete frame is converted (algo/scan3d) into the caller's
//   cloud: Ready; a frame refused by the conversion: Failed (Frame); more
//   points than the cloud holds: Failed (Capacity); missing packets: Failed
//   (Incomplete), the camera kept; no frame within `frame_timeout`: Failed
//   (Timeout) and the camera closed (a late frame would be taken for the
//   next scan; a camera that stopped answering is reopened); control lost
//   (Aravis's heartbeat): Failed (Lost) and the camera closed.
// - Reconnection: after a failed open or a close the next open waits
//   `delay`, reconnect_min doubling per failure up to reconnect_max, back to
//   reconnect_min after a good open.
// - trigger_target(): a GenICam 3D camera does not measure the calibration
//   target here: Failed (Unsupported) at the next step.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "algo/base/expected.hpp"
#include "drivers/driver_error.hpp"
#include "algo/scan3d/coord3d_frame.hpp"
#include "hal/camera3d.hpp"
#include "hal/clock.hpp"
#include "hal/scanner.hpp"

namespace ovicut::drivers {

struct GenicamScannerOptions {
  hal::Nanos frame_timeout = hal::ms_to_ns(3000);  // step's first sight of the trigger to the frame
  hal::Nanos reconnect_min = hal::ms_to_ns(100);
  hal::Nanos reconnect_max = hal::ms_to_ns(2000);
  hal::Nanos wait_slice = hal::ms_to_ns(2);  // one step's wait for a frame
  hal::Nanos period = hal::ms_to_ns(2);      // start_thread(): one step per period at most
  // An incomplete frame (GVSP packets lost and not resent) is triggered
  // again this many times before the scan fails: the carcass stands still at
  // the pose, so a second capture is as good as the first.
  int frame_retries = 2;
};

enum class GenicamError : std::uint8_t {
  None,
  Timeout,
  Incomplete,
  Lost,
  NotFound,
  OpenFailed,
  Frame,
  Capacity,
  Unsupported
};
const char* to_string(GenicamError e);

// What the status shows of the camera (any thread).
struct GenicamStatus {
  bool connected = false;
  GenicamError last_error = GenicamError::None;
  std::uint64_t scans = 0, failed_scans = 0;
  std::uint64_t retried_frames = 0;  // incomplete frames triggered again (frame_retries)
  hal::CameraCounters camera;
};

class GenicamScanner final : public hal::Scanner {
 public:
  static constexpr std::size_t kMaxReason = 255;

  GenicamScanner(hal::Camera3d& camera, const hal::Clock& clock, GenicamScannerOptions options);
  ~GenicamScanner() override;
  GenicamScanner(const GenicamScanner&) = delete;
  GenicamScanner& operator=(const GenicamScanner&) = delete;

  // The options' sanity (timeouts > 0, min <= max). No I/O.
  Expected<void, DriverError> configure();
  // One step of the state machine (the driver's thread or a test).
  void step(hal::Nanos now);
  // Runs step on its own thread until stop_thread() (or the destructor).
  void start_thread();
  void stop_thread();

  bool trigger(cloud::PointCloud& out) override;
  bool trigger_target() override;
  hal::ScanState poll() override { return state_.load(std::memory_order_acquire); }
  [[nodiscard]] Pose target() const override { return Pose{}; }
  void acknowledge() override;
  [[nodiscard]] const char* failure_reason() const override { return reason(); }

  [[nodiscard]] GenicamError last_error() const { return error_.load(std::memory_order_acquire); }
  // Why the last scan failed, in words (valid while poll() says Failed).
  [[nodiscard]] const char* reason() const { return reason_.data(); }
  [[nodiscard]] bool connected() const { return connected_.load(std::memory_order_acquire); }
  [[nodiscard]] GenicamStatus status() const;

 private:
  enum class Phase : std::uint8_t { Closed, Open, Armed };
  void finish(GenicamError e, const char* why);
  void close_and_back_off(hal::Nanos now);
  void try_open(hal::Nanos now);
  void step_armed(hal::Nanos now);

  hal::Camera3d& camera_;
  const hal::Clock& clock_;
  GenicamScannerOptions opt_;
  scan3d::Scan3dParams params_;
  Phase phase_ = Phase::Closed;  // driver thread only
  hal::Nanos next_attempt_ = 0, delay_;
  hal::Nanos deadline_ = -1;  // of the job step() is working on; -1: none seen yet
  int retries_left_ = 0;      // of the job step() is working on
  GenicamError open_error_ = GenicamError::NotFound;

  cloud::PointCloud* out_ = nullptr;  // written by the caller while Idle, read after job_
  bool target_job_ = false;
  std::array<char, kMaxReason + 1> reason_{};
  std::atomic<hal::ScanState> state_{hal::ScanState::Idle};
  std::atomic<GenicamError> error_{GenicamError::None};
  std::atomic<bool> job_{false}, connected_{false}, quit_{false};
  std::atomic<std::uint64_t> scans_{0}, failed_{0}, retried_{0};
  // The camera's counters, copied after every step (status() from any thread).
  std::atomic<std::uint64_t> frames_{0}, failed_frames_{0}, resent_{0}, missing_{0};
  std::atomic<std::uint32_t> opens_{0};
  std::thread thread_;
};

}  // namespace ovicut::drivers
