#pragma once
// Scanner: the 3D scanner on the scanning robot's flange. One trigger gives
// one point cloud in the scanner frame {S} (calibration mode: one measured
// target pose B = {S}->{T}).
//
// Contract: trigger() and poll() never block and never allocate; the
// implementation acquires on its own thread or device. The cloud is written
// into the buffer the caller handed to trigger(), which the caller reserved
// at start-up and must not touch until poll() says Ready or Failed. A
// delivery larger than the buffer's capacity is cut there and reported as
// Failed (the cell never plans on a clipped scan).
#include <cstdint>

#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"

namespace ovicut::hal {

enum class ScanState : std::uint8_t { Idle, Busy, Ready, Failed };

class Scanner {
 public:
  virtual ~Scanner() = default;
  // Starts one acquisition into `out` (cleared by the scanner). False when busy.
  virtual bool trigger(cloud::PointCloud& out) = 0;
  // Starts one measurement of the calibration target. False when busy.
  virtual bool trigger_target() = 0;
  virtual ScanState poll() = 0;
  // The target pose {S}->{T} of the last Ready target measurement.
  [[nodiscard]] virtual Pose target() const = 0;
  // Back to Idle after Ready or Failed.
  virtual void acknowledge() = 0;
  // Why the last scan failed, in words, for the journal (read while poll()
  // says Failed, before acknowledge(); no allocation). "" when unknown.
  [[nodiscard]] virtual const char* failure_reason() const { return ""; }
};

}  // namespace ovicut::hal
