#include "hal/linux/aravis_camera.hpp"

#include <arv.h>

#include <cstdio>
#include <cstring>

namespace ovicut::hal {
namespace {

ArvCamera* cam(void* p) { return static_cast<ArvCamera*>(p); }
ArvStream* stream(void* p) { return static_cast<ArvStream*>(p); }

std::string take(GError*& e) {
  std::string s = e != nullptr ? e->message : "unknown error";
  g_clear_error(&e);
  return s;
}

void on_control_lost(ArvDevice*, gpointer flag) {
  static_cast<std::atomic<bool>*>(flag)->store(true, std::memory_order_release);
}

}  // namespace

AravisCamera::AravisCamera(AravisCameraOptions options) : opt_(std::move(options)) {}

AravisCamera::~AravisCamera() { close(); }

CameraFault AravisCamera::fail(CameraFault f, const std::string& why) {
  std::snprintf(detail_.data(), detail_.size(), "%s", why.c_str());
  return f;
}

Expected<scan3d::Scan3dParams, CameraFault> AravisCamera::open() {
  close();
  lost_.store(false);
  std::string id = opt_.address;
  const std::string who = opt_.serial.empty() ? "at " + opt_.address : "with serial " + opt_.serial;
  if (!opt_.serial.empty()) {
    arv_update_device_list();
    id.clear();
    std::string seen;
    for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
      const char* s = arv_get_device_serial_nbr(i);
      if (s != nullptr && opt_.serial == s) id = arv_get_device_id(i);
      if (s != nullptr) seen += std::string(seen.empty() ? "" : ", ") + s;
    }
    if (id.empty())
      return unexpected(fail(CameraFault::NotFound,
                             "no GigE Vision camera " + who + " (found: " + (seen.empty() ? "none" : seen) + ")"));
  }
  GError* e = nullptr;
  ArvCamera* c = arv_camera_new(id.c_str(), &e);
  if (c == nullptr) return unexpected(fail(CameraFault::NotFound, "no GigE Vision camera " + who + ": " + take(e)));
  camera_ = c;
  lost_handler_ = g_signal_connect(arv_camera_get_device(c), "control-lost", G_CALLBACK(on_control_lost), &lost_);

  auto refuse = [&](const std::string& what) {
    const std::string msg = "camera " + who + ": " + what + ": " + take(e);
    close();
    return unexpected(fail(CameraFault::OpenFailed, msg));
  };
  if (!opt_.pixel_format.empty()) {
    arv_camera_set_string(c, "PixelFormat", opt_.pixel_format.c_str(), &e);
    if (e) return refuse("PixelFormat " + opt_.pixel_format);
  }
  arv_camera_set_acquisition_mode(c, ARV_ACQUISITION_MODE_CONTINUOUS, &e);
  if (!e) arv_camera_set_string(c, "TriggerSelector", "FrameStart", &e);
  if (!e) arv_camera_set_string(c, "TriggerMode", "On", &e);
  if (!e) arv_camera_set_string(c, "TriggerSource", "Software", &e);
  if (e) return refuse("software trigger");
  if (opt_.exposure_us > 0) {
    arv_camera_set_exposure_time(c, opt_.exposure_us, &e);
    if (e) return refuse("ExposureTime");
  }
  const auto has = [&](const char* f) { return arv_camera_is_feature_available(c, f, nullptr) != 0; };
  if (has("Scan3dDistanceUnit")) {
    const char* unit = arv_camera_get_string(c, "Scan3dDistanceUnit", &e);
    if (e) return refuse("Scan3dDistanceUnit");
    if (unit == nullptr || std::strcmp(unit, "Millimeter") != 0) {
      const std::string msg =
          "camera " + who + ": Scan3dDistanceUnit is " + (unit ? unit : "?") + " (expected Millimeter)";
      close();
      return unexpected(fail(CameraFault::OpenFailed, msg));
    }
  }
  if (has("Scan3dCoordinateSelector")) {
    arv_camera_set_string(c, "Scan3dCoordinateSelector", "CoordinateC", &e);
    if (e) return refuse("Scan3dCoordinateSelector");
  }
  scan3d::Scan3dParams p;
  const auto real = [&](const char* f, double& v) {
    if (!e && has(f)) v = arv_camera_get_float(c, f, &e);
  };
  real("Scan3dCoordinateScale", p.scale);
  real("Scan3dCoordinateOffset", p.offset);
  real("Scan3dFocalLength", p.focal_length_px);
  real("Scan3dPrincipalPointU", p.principal_u_px);
  real("Scan3dPrincipalPointV", p.principal_v_px);
  real("Scan3dInvalidDataValue", p.invalid_value);
  if (!e && has("Scan3dInvalidDataFlag")) p.invalid_flag = arv_camera_get_boolean(c, "Scan3dInvalidDataFlag", &e);
  if (e) return refuse("Scan3d features");

  ArvStream* s = arv_camera_create_stream(c, nullptr, nullptr, &e);
  if (s == nullptr) return refuse("stream");
  stream_ = s;
  if (ARV_IS_GV_STREAM(s)) {
    g_object_set(s, "packet-resend", ARV_GV_STREAM_PACKET_RESEND_ALWAYS, "packet-timeout", opt_.packet_timeout_us,
                 "frame-retention", opt_.frame_retention_us, nullptr);
  }
  const guint payload = arv_camera_get_payload(c, &e);
  if (e) return refuse("PayloadSize");
  for (int i = 0; i < opt_.buffers; ++i) arv_stream_push_buffer(s, arv_buffer_new_allocate(payload));
  arv_camera_start_acquisition(c, &e);
  if (e) return refuse("AcquisitionStart");
  ++session_.opens;
  detail_[0] = '\0';
  return p;
}

void AravisCamera::read_stream_counters() {
  if (stream_ == nullptr) return;
  guint64 completed = 0, failures = 0, underruns = 0;
  arv_stream_get_statistics(stream(stream_), &completed, &failures, &underruns);
  session_.frames = completed;
  session_.failed_frames = failures;
  if (ARV_IS_GV_STREAM(stream_)) {
    guint64 resent = 0, missing = 0;
    arv_gv_stream_get_statistics(ARV_GV_STREAM(stream_), &resent, &missing);
    session_.resent_packets = resent;
    session_.missing_packets = missing;
  }
}

CameraCounters AravisCamera::counters() const {
  CameraCounters c = total_;
  c.frames += session_.frames;
  c.failed_frames += session_.failed_frames;
  c.resent_packets += session_.resent_packets;
  c.missing_packets += session_.missing_packets;
  c.opens += session_.opens;
  return c;
}

void AravisCamera::close() {
  if (camera_ == nullptr) return;
  release_frame();
  read_stream_counters();
  if (!lost()) arv_camera_stop_acquisition(cam(camera_), nullptr);
  if (stream_ != nullptr) g_object_unref(stream(stream_));  // joins the receiver thread
  stream_ = nullptr;
  g_signal_handler_disconnect(arv_camera_get_device(cam(camera_)), lost_handler_);
  g_object_unref(cam(camera_));
  camera_ = nullptr;
  total_ = counters();
  session_ = {};
}

// A buffer already in the stream's output queue answers no trigger of ours: a
// late frame of an earlier trigger (its pose is not this scan's), or a buffer
// Aravis 0.8's packet-socket receiver handed back unfilled (status CLEARED)
// for the unfiltered loopback packets it caught before its BPF filter was
// attached. All go back to the input queue before the trigger.
void AravisCamera::drain_stale_buffers() {
  for (ArvBuffer* b = arv_stream_try_pop_buffer(stream(stream_)); b != nullptr;
       b = arv_stream_try_pop_buffer(stream(stream_)))
    arv_stream_push_buffer(stream(stream_), b);
}

CameraFault AravisCamera::trigger() {
  if (camera_ == nullptr) return fail(CameraFault::Lost, "camera not open");
  release_frame();
  drain_stale_buffers();
  GError* e = nullptr;
  arv_camera_software_trigger(cam(camera_), &e);
  if (e) return fail(CameraFault::Lost, "TriggerSoftware: " + take(e));
  return CameraFault::None;
}

CameraFault AravisCamera::wait_frame(Nanos wait, scan3d::FrameView& out, bool& got) {
  got = false;
  if (stream_ == nullptr) return fail(CameraFault::Lost, "camera not open");
  release_frame();
  ArvBuffer* b = arv_stream_timeout_pop_buffer(stream(stream_), static_cast<guint64>(wait / 1000));
  if (b == nullptr) return CameraFault::None;
  read_stream_counters();
  const ArvBufferStatus st = arv_buffer_get_status(b);
  if (st == ARV_BUFFER_STATUS_CLEARED) {  // never filled (see drain_stale_buffers): not a frame, keep waiting
    arv_stream_push_buffer(stream(stream_), b);
    return CameraFault::None;
  }
  if (st != ARV_BUFFER_STATUS_SUCCESS) {
    arv_stream_push_buffer(stream(stream_), b);
    const char* why = st == ARV_BUFFER_STATUS_MISSING_PACKETS   ? "missing packets after resend requests"
                      : st == ARV_BUFFER_STATUS_SIZE_MISMATCH   ? "frame larger than the buffer"
                      : st == ARV_BUFFER_STATUS_TIMEOUT         ? "frame not complete within the frame retention"
                      : st == ARV_BUFFER_STATUS_WRONG_PACKET_ID ? "a packet of another frame in the frame"
                      : st == ARV_BUFFER_STATUS_ABORTED         ? "frame aborted by the stream"
                                                                : "frame refused by the stream";
    std::snprintf(detail_.data(), detail_.size(), "%s (ArvBufferStatus %d)", why, static_cast<int>(st));
    return CameraFault::Incomplete;
  }
  held_ = b;
  size_t size = 0;
  out.data = static_cast<const std::byte*>(arv_buffer_get_image_data(b, &size));
  out.size = size;
  out.pixel_format = arv_buffer_get_image_pixel_format(b);
  out.width = static_cast<std::uint32_t>(arv_buffer_get_image_width(b));
  out.height = static_cast<std::uint32_t>(arv_buffer_get_image_height(b));
  got = true;
  return CameraFault::None;
}

void AravisCamera::release_frame() {
  if (held_ == nullptr) return;
  arv_stream_push_buffer(stream(stream_), static_cast<ArvBuffer*>(held_));
  held_ = nullptr;
}

}  // namespace ovicut::hal
