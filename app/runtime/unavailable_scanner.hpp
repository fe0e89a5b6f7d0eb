#pragma once
// The scanner of a cell configured without a scanner transport: every trigger
// fails, so the cell holds with SCAN_FAILED rather than cutting blind
// (docs/cell.md).
#include "hal/scanner.hpp"

namespace ovicut::app {

class UnavailableScanner final : public hal::Scanner {
 public:
  bool trigger(cloud::PointCloud&) override {
    state_ = hal::ScanState::Failed;
    return true;
  }
  bool trigger_target() override {
    state_ = hal::ScanState::Failed;
    return true;
  }
  hal::ScanState poll() override { return state_; }
  [[nodiscard]] Pose target() const override { return Pose{}; }
  void acknowledge() override { state_ = hal::ScanState::Idle; }
  [[nodiscard]] const char* failure_reason() const override { return "no scanner configured ([scanner] transport)"; }

 private:
  hal::ScanState state_ = hal::ScanState::Idle;
};

}  // namespace ovicut::app
