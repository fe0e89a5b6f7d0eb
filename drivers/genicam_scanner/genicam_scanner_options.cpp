#include "drivers/genicam_scanner/genicam_scanner_options.hpp"

#include <stdexcept>

namespace ovicut::drivers {

hal::AravisCameraOptions aravis_camera_options(const config::ScannerConfig& cfg) {
  hal::AravisCameraOptions o;
  o.serial = cfg.serial;
  o.address = cfg.serial.empty() ? cfg.address : "";
  o.pixel_format = cfg.pixel_format;
  o.exposure_us = cfg.exposure_us;
  return o;
}

GenicamScannerOptions genicam_scanner_options(const config::ScannerConfig& cfg) {
  GenicamScannerOptions o;
  o.frame_timeout = hal::ms_to_ns(cfg.trigger_timeout_ms);
  return o;
}

namespace {
// Owns the camera the scanner steps; the scanner's thread is stopped first.
class OwnedGenicamScanner final : public hal::Scanner {
 public:
  OwnedGenicamScanner(const config::ScannerConfig& cfg, const hal::Clock& clock)
      : camera_(aravis_camera_options(cfg)), scanner_(camera_, clock, genicam_scanner_options(cfg)) {
    if (auto ok = scanner_.configure(); !ok) throw std::runtime_error("[scanner] genicam: " + ok.error());
    scanner_.start_thread();
  }
  ~OwnedGenicamScanner() override { scanner_.stop_thread(); }
  OwnedGenicamScanner(const OwnedGenicamScanner&) = delete;
  OwnedGenicamScanner& operator=(const OwnedGenicamScanner&) = delete;
  bool trigger(cloud::PointCloud& out) override { return scanner_.trigger(out); }
  bool trigger_target() override { return scanner_.trigger_target(); }
  hal::ScanState poll() override { return scanner_.poll(); }
  [[nodiscard]] Pose target() const override { return scanner_.target(); }
  void acknowledge() override { scanner_.acknowledge(); }

 private:
  hal::AravisCamera camera_;
  GenicamScanner scanner_;
};
}  // namespace

std::unique_ptr<hal::Scanner> make_genicam_scanner(const config::ScannerConfig& cfg, const hal::Clock& clock) {
  return std::make_unique<OwnedGenicamScanner>(cfg, clock);
}

}  // namespace ovicut::drivers
