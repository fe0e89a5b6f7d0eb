#pragma once
// [scanner] with transport = "genicam" (docs/scanner-link.md) to the options
// of the camera (hal::AravisCamera) and of the driver (GenicamScanner):
// trigger_timeout_ms is the frame timeout, trigger to complete frame.
#include <memory>

#include "config/cell_config.hpp"
#include "drivers/genicam_scanner/genicam_scanner.hpp"
#include "hal/linux/aravis_camera.hpp"

namespace ovicut::drivers {

hal::AravisCameraOptions aravis_camera_options(const config::ScannerConfig& cfg);
GenicamScannerOptions genicam_scanner_options(const config::ScannerConfig& cfg);

// The cell's scanner for transport = "genicam": an AravisCamera and its
// GenicamScanner, configured and stepping on their own thread (`ovicut run`).
// Throws std::runtime_error at start-up when the options are refused.
std::unique_ptr<hal::Scanner> make_genicam_scanner(const config::ScannerConfig& cfg, const hal::Clock& clock);

}  // namespace ovicut::drivers
