#pragma once
// GenicamCameraSim: a GigE Vision 3D camera on loopback for the tests and
// `ovicut sim-camera`, built on Aravis's ArvGvFakeCamera (its GVCP control
// channel and GVSP stream, Aravis's own threads) with our GenICam XML
// (camera_xml.hpp: the SFNC 3D features, Coord3D_ABC32f and Coord3D_C16).
//
// - start(): writes the XML to a temporary file (the fake camera reads it at
//   construction), makes the fake camera on `interface` (an address of a
//   local interface: 127.0.0.1 on a plain loopback), writes the sensor size
//   and the Scan3d registers, and installs the fill callback. False, with
//   the reason, when the camera does not run (GVCP port 3956 taken...).
// - Every frame the camera sends is rendered when it is sent: the cloud
//   source gives the points the scanner sees now ({S}, mm; in the e2e
//   harness the carcass model from the scanning robot simulator's true
//   pose, as the TCP bridge does), projected through the pinhole model
//   (nearest point per pixel) and encoded in the PixelFormat the client set.
//   Pixels without a point carry the invalid value (C = 0).
// - stop(): the fake camera stops answering (its thread joined, sockets
//   closed): to the client, a camera unplugged. start() again: it comes back.
// - set_lost_packet_ratio(r): each GVSP packet is dropped with probability
//   r (1: no frame arrives at all); the fake camera ignores resend requests.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "algo/cloud/point_cloud.hpp"
#include "config/cell_config.hpp"

namespace ovicut::sim {

struct GenicamCameraOptions {
  std::string interface = "127.0.0.1";
  std::string serial = "OVC3D01";  // < 16 characters
  std::uint32_t width = 64, height = 48;
  double focal_length_px = 80, principal_u_px = 31.5, principal_v_px = 23.5;
  double scale_mm = 0.02, offset_mm = 300;   // C16: z = C * scale + offset
  std::uint32_t pixel_format = 0x026000C0u;  // Coord3D_ABC32f until the client sets it
};

// The pixel grid of the simulated scanner (sim/scanner/scanner_model.hpp):
// f = 1 / angular step, the grid wide enough for every ray of the field of
// view, the depth range [range_min - 10, range_max + 10] mm in C16.
GenicamCameraOptions camera_options_for(const config::ScannerConfig& scanner, const config::SimConfig& sim);

class GenicamCameraSim {
 public:
  using CloudSource = std::function<void(std::uint64_t frame, std::vector<cloud::Point>& out)>;

  GenicamCameraSim(GenicamCameraOptions options, CloudSource source);
  ~GenicamCameraSim();
  GenicamCameraSim(const GenicamCameraSim&) = delete;
  GenicamCameraSim& operator=(const GenicamCameraSim&) = delete;

  bool start(std::string* error);
  void stop();
  [[nodiscard]] bool running() const { return camera_ != nullptr; }
  void set_lost_packet_ratio(double r);

  [[nodiscard]] std::uint64_t frames() const { return frames_.load(); }
  [[nodiscard]] const GenicamCameraOptions& options() const { return opt_; }

  // The frame for `points` in the given pixel format, as the camera sends it
  // (also for the tests of the conversion against the simulator's encoding).
  void encode(const std::vector<cloud::Point>& points, std::uint32_t pixel_format, std::byte* data, std::size_t size);

 private:
  static void fill(void* buffer, void* self, std::uint32_t pixel_format);

  GenicamCameraOptions opt_;
  CloudSource source_;
  void* camera_ = nullptr;  // ArvGvFakeCamera*, kept out of this header (GLib)
  std::vector<cloud::Point> points_;
  std::vector<float> zbuf_;
  std::atomic<std::uint64_t> frames_{0};
};

}  // namespace ovicut::sim
