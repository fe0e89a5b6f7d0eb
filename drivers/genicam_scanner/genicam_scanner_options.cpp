#include "drivers/genicam_scanner/genicam_scanner_options.hpp"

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
  o.frame_retries = cfg.frame_retries;
  return o;
}

AravisGenicamScanner::AravisGenicamScanner(const config::ScannerConfig& cfg, const hal::Clock& clock)
    : camera_(aravis_camera_options(cfg)), scanner_(camera_, clock, genicam_scanner_options(cfg)) {}

Expected<void, DriverError> AravisGenicamScanner::configure() {
  if (auto ok = scanner_.configure(); !ok) return ok;
  scanner_.start_thread();  // the camera is opened by the driver's thread, never here
  return {};
}

// The scanner's thread stops before the camera it steps is closed.
AravisGenicamScanner::~AravisGenicamScanner() { scanner_.stop_thread(); }

}  // namespace ovicut::drivers
