#pragma once
// AravisCamera: hal::Camera3d over GigE Vision through Aravis 0.8 (Debian
// libaravis-dev). Aravis runs its own GLib threads (the stream's receiver,
// the device's heartbeat); this class is called only from the GenICam
// scanner driver's thread, never from the control cycle's.
//
// open():
// - by serial: Aravis's device discovery (arv_update_device_list, ~1 s on
//   the networks of every interface), the camera whose DeviceSerialNumber is
//   `serial`; NotFound names the serials that did answer. By address: opened
//   directly (GVCP to ADDRESS:3956).
// - PixelFormat (when set), AcquisitionMode Continuous, TriggerSelector
//   FrameStart, TriggerMode On, TriggerSource Software, ExposureTime (when
//   > 0); Scan3dDistanceUnit must be Millimeter (when the camera has it);
//   with Scan3dCoordinateSelector = CoordinateC it reads
//   Scan3dCoordinateScale/Offset, Scan3dInvalidDataFlag/Value,
//   Scan3dFocalLength and Scan3dPrincipalPointU/V (scale 1, offset 0 and no
//   invalid value when absent; C16 needs the focal length).
// - a stream with `buffers` buffers of PayloadSize, packet resend on, the
//   packet timeout and frame retention below, then AcquisitionStart.
// A frame with missing packets after the resend requests is given up by the
// stream after frame_retention: Incomplete. "control-lost" from Aravis's
// heartbeat thread sets lost().
//
// Known cost: a register access to a camera that vanished waits Aravis's
// GVCP timeout (500 ms x retries) before failing; close() skips the
// AcquisitionStop when the camera is known lost.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "hal/camera3d.hpp"

namespace ovicut::hal {

struct AravisCameraOptions {
  std::string serial;        // DeviceSerialNumber; or
  std::string address;       // IPv4 address (one of the two, serial first)
  std::string pixel_format;  // "Coord3D_ABC32f", "Coord3D_C16", or empty: as the camera is
  double exposure_us = 0;    // 0: as the camera is
  int buffers = 8;           // stray buffers Aravis hands back unfilled must not starve a frame
  std::uint32_t packet_timeout_us = 20'000;
  std::uint32_t frame_retention_us = 200'000;
};

class AravisCamera final : public Camera3d {
 public:
  explicit AravisCamera(AravisCameraOptions options);  // no I/O
  ~AravisCamera() override;
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  Expected<scan3d::Scan3dParams, CameraFault> open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return camera_ != nullptr; }
  CameraFault trigger() override;
  CameraFault wait_frame(Nanos wait, scan3d::FrameView& out, bool& got) override;
  void release_frame() override;
  [[nodiscard]] bool lost() const override { return lost_.load(std::memory_order_acquire); }
  [[nodiscard]] CameraCounters counters() const override;
  [[nodiscard]] const char* detail() const override { return detail_.data(); }

 private:
  CameraFault fail(CameraFault f, const std::string& why);
  void read_stream_counters();
  void drain_stale_buffers();

  AravisCameraOptions opt_;
  void* camera_ = nullptr;  // ArvCamera*; GLib types stay out of this header
  void* stream_ = nullptr;  // ArvStream*
  void* held_ = nullptr;    // ArvBuffer* between wait_frame and release_frame
  unsigned long lost_handler_ = 0;
  std::atomic<bool> lost_{false};
  CameraCounters total_{}, session_{};  // closed sessions' sum, the open one's
  std::array<char, 256> detail_{};
};

}  // namespace ovicut::hal
