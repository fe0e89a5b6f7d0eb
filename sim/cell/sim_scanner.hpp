#pragma once
// SimScanner: a hal::Scanner over the scanner model (sim/scanner) and the
// carcass model (sim/carcass). The scanner's pose comes from where the
// simulated scanning robot really is (its true flange, not what it reports),
// through the configuration's true X and Y, so calibration and reporting
// errors show up in the merged cloud as they would in a real cell.
//
// Rendering runs on its own thread (the cycle never waits on it); in
// simulated time the harness calls wait() before advancing the clock so that
// runs are deterministic. A scan takes `acquire` of simulated time.
//
// Calibration mode: trigger_target() measures the target on the cutting
// robot's true flange, B = (A X)^-1 Y C Z with the true X, Y, Z of [sim],
// with the calibration's pose-noise model ([calibration] noise_rot_deg,
// noise_mm: B times exp of a rotation vector, translation off per axis).
// A target outside the scanner's range or field of view is not seen: Failed.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "config/cell_config.hpp"
#include "hal/clock.hpp"
#include "hal/scanner.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace ovicut::sim {

class RobotSimulator;

class SimScanner final : public hal::Scanner {
 public:
  SimScanner(const config::CellConfig& cfg, const hal::Clock& clock, const RobotSimulator& scan_robot,
             const RobotSimulator& cut_robot, hal::Nanos acquire = hal::ms_to_ns(300));
  ~SimScanner() override;
  SimScanner(const SimScanner&) = delete;
  SimScanner& operator=(const SimScanner&) = delete;

  // The carcass on the hook (copied; the scanner sees nothing when none).
  void set_carcass(const CarcassModel* carcass);
  void set_fail_next(bool fail) { fail_next_ = fail; }

  bool trigger(cloud::PointCloud& out) override;
  bool trigger_target() override;
  hal::ScanState poll() override;
  [[nodiscard]] Pose target() const override { return target_; }
  void acknowledge() override;
  [[nodiscard]] const char* failure_reason() const override { return reason_; }

  // Blocks until a running render has finished (simulated-time harness only).
  void wait();
  [[nodiscard]] std::uint64_t scans() const { return scans_; }

 private:
  void run();
  Pose scanner_pose() const;  // {O2}->{S}, true

  const char* reason_ = "";  // of the last Failed (a literal)
  const config::CellConfig& cfg_;
  const hal::Clock& clock_;
  const RobotSimulator& scan_robot_;
  const RobotSimulator& cut_robot_;
  hal::Nanos acquire_;
  ScannerModel model_;
  const CarcassModel* carcass_ = nullptr;
  cloud::PointCloud* out_ = nullptr;
  Pose T_O2_S_;
  Pose target_;
  bool target_job_ = false;
  bool target_seen_ = false;
  std::mt19937_64 rng_;
  bool fail_next_ = false;
  hal::Nanos due_ = 0;
  std::uint64_t scans_ = 0;
  std::atomic<int> state_{0};  // hal::ScanState
  std::atomic<bool> rendering_{false}, job_{false}, quit_{false}, render_ok_{true};
  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  std::thread thread_;
};

}  // namespace ovicut::sim
