#pragma once
// Camera3d: a GenICam 3D camera as the GenICam scanner driver sees it
// (drivers/genicam_scanner). The Linux implementation is Aravis over GigE
// Vision (hal/linux/aravis_camera.hpp); the driver's tests also use a fake.
//
// Contract: every call may block on the network (bounded: open by its
// discovery and register timeouts, wait_frame by `wait`) and runs on the
// driver's own thread, never on the control cycle's. open() may allocate
// (stream buffers); trigger(), wait_frame() and release_frame() do not.
#include <cstdint>

#include "algo/base/expected.hpp"
#include "algo/scan3d/coord3d_frame.hpp"
#include "hal/clock.hpp"

namespace ovicut::hal {

enum class CameraFault : std::uint8_t {
  None,
  NotFound,    // no camera with that serial or address answers
  OpenFailed,  // found, but cannot be opened or configured (features refused)
  Incomplete,  // a frame with missing packets, or a buffer of the wrong size
  Lost,        // the control channel is lost (heartbeat, a refused command)
};
const char* to_string(CameraFault f);

// Counters since the camera object was made (summed over reconnections).
struct CameraCounters {
  std::uint64_t frames = 0;           // complete frames received
  std::uint64_t failed_frames = 0;    // frames the stream gave up on
  std::uint64_t resent_packets = 0;   // GVSP packets received again after a resend request
  std::uint64_t missing_packets = 0;  // GVSP packets never received
  std::uint32_t opens = 0;            // successful opens (1 + reconnections)
};

class Camera3d {
 public:
  virtual ~Camera3d() = default;
  // Finds and opens the camera, sets the software trigger, exposure and pixel
  // format, reads the Scan3d parameters, starts the stream. On failure the
  // camera is closed and detail() says why.
  virtual Expected<scan3d::Scan3dParams, CameraFault> open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;
  // One software trigger (TriggerSoftware).
  virtual CameraFault trigger() = 0;
  // Waits at most `wait` for the next frame: None with `got` set when one is
  // held in `out` (valid until release_frame()); None without `got` when
  // nothing arrived yet; Incomplete when the stream gave up on a frame.
  virtual CameraFault wait_frame(Nanos wait, scan3d::FrameView& out, bool& got) = 0;
  virtual void release_frame() = 0;
  // The control channel was lost since open() (any thread may ask).
  [[nodiscard]] virtual bool lost() const = 0;
  [[nodiscard]] virtual CameraCounters counters() const = 0;
  // Why the last open() or call failed (NUL-terminated, owned by the camera).
  [[nodiscard]] virtual const char* detail() const = 0;
};

}  // namespace ovicut::hal
