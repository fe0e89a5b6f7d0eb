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
// The constructor throws std::runtime_error at start-up when the options are
// refused; status() is the driver's (atomics, any thread, no allocation).
class AravisGenicamScanner final : public hal::Scanner {
 public:
  AravisGenicamScanner(const config::ScannerConfig& cfg, const hal::Clock& clock);
  ~AravisGenicamScanner() override;
  AravisGenicamScanner(const AravisGenicamScanner&) = delete;
  AravisGenicamScanner& operator=(const AravisGenicamScanner&) = delete;
  // Start-up: the options, then the driver's thread (which opens the camera).
  Expected<void, DriverError> configure();

  bool trigger(cloud::PointCloud& out) override { return scanner_.trigger(out); }
  bool trigger_target() override { return scanner_.trigger_target(); }
  hal::ScanState poll() override { return scanner_.poll(); }
  [[nodiscard]] Pose target() const override { return scanner_.target(); }
  void acknowledge() override { scanner_.acknowledge(); }
  [[nodiscard]] const char* failure_reason() const override { return scanner_.failure_reason(); }
  [[nodiscard]] GenicamStatus status() const { return scanner_.status(); }

 private:
  hal::AravisCamera camera_;
  GenicamScanner scanner_;
};

}  // namespace ovicut::drivers
