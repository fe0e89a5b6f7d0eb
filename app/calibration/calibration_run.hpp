#pragma once
// CalibrationRun: the cell's calibration mode (spec cell.md; docs/calibration.md),
// one step per control period inside Execute, with interlock C1 in force
// (no carcass, cutter off, the two robots never moving at the same time).
//
// For each configured pose pair i (config [calibration] scan_robot_poses_deg,
// cut_robot_poses_deg), starting with both robots parked:
//   cut_move     the cutting robot goes to calibration pose i (presents the
//                target) while the scanning robot stands parked;
//   scan_move    the scanning robot goes to calibration pose i while the
//                cutting robot stands still;
//   settle       both stand still for [scan] hold_s;
//   poses        RequestPose to both: A_i (scanning robot) and C_i (cutting
//                robot) are the poses they report at standstill, not the
//                commanded ones;
//   measure      the scanner measures the target: B_i;
//   scan_park    the scanning robot parks before the cutting robot moves again.
// After the last pair the cutting robot parks too, and the samples are solved
// (CalibrationWorker, off the cycle's thread), checked against the validity
// limits and saved. Each motion is commanded only after the other robot has
// reported standstill, so C1 holds by construction; the interlock table checks
// it again on every command (Cell::permit).
//
// No allocation after construction (the sample buffer is reserved from
// capacity.max_calibration_samples), no exceptions: step() returns Running,
// Done or Failed, and failure() says which alarm and why.
#include <cstdint>
#include <vector>

#include "algo/calib/types.hpp"
#include "app/calibration/calibration_worker.hpp"
#include "app/safety/alarms.hpp"
#include "app/safety/interlocks.hpp"
#include "config/cell_config.hpp"
#include "drivers/robot_link/robot_link.hpp"
#include "hal/clock.hpp"
#include "hal/scanner.hpp"

namespace ovicut::app {

enum class CalibStep : std::uint8_t { Idle, CutMove, ScanMove, Settle, Poses, Measure, ScanPark, CutPark, Solve, Done };
const char* to_string(CalibStep s);

enum class CalibRunStatus : std::uint8_t { Running, Done, Failed };

struct CalibRunFailure {
  AlarmCode alarm = AlarmCode::CalibrationInvalid;
  CalibFailure reason = CalibFailure::None;
  std::int32_t detail = 0;  // robot 1/2 for robot alarms, else the reason
  const char* rule = "";    // interlock id when an interlock refused it
  const char* text = "";    // valid while the run lives
};

// What the run needs from the cell each period.
struct CalibIo {
  drivers::RobotLink& scan;
  drivers::RobotLink& cut;
  hal::Scanner& scanner;
  const InterlockInputs& in;
};

class CalibrationRun {
 public:
  // `file`: where calib.json is saved. The worker's thread starts here.
  CalibrationRun(const config::CellConfig& cfg, std::string file, hal::Nanos motion_timeout);

  // Why the configured pose lists cannot run (nullptr: they can).
  [[nodiscard]] const char* pose_list_problem() const;
  // Starts the mode (robots parked, checked by the cell). False with failure() set
  // when the pose lists cannot run.
  bool start(hal::Nanos now);
  CalibRunStatus step(hal::Nanos now, const CalibIo& io);
  // Ends the run without saving (an alarm took the cell out of Execute).
  void abandon();
  // A rollback to calib.json.previous on the worker (calibration_worker.hpp);
  // never while a run is active. poll_rollback(): Running until the worker
  // is done, then Done (result()) or Failed (rollback_failure(),
  // rollback_error()), once.
  bool start_rollback();
  CalibRunStatus poll_rollback();
  [[nodiscard]] CalibFailure rollback_failure() const { return rollback_failure_; }
  [[nodiscard]] const char* rollback_error() const { return worker_.error(); }

  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] CalibStep step_name() const { return step_; }
  [[nodiscard]] int pose_index() const { return i_; }
  [[nodiscard]] int pose_count() const { return n_; }
  [[nodiscard]] std::size_t samples_taken() const { return samples_.size(); }
  [[nodiscard]] const std::vector<calib::Sample>& samples() const { return samples_; }
  [[nodiscard]] const CalibRunFailure& failure() const { return failure_; }
  [[nodiscard]] const CalibRunResult& result() const { return worker_.result(); }
  [[nodiscard]] const std::string& file() const { return worker_.file(); }
  // Blocks while the worker solves (simulated-time harness only).
  void wait_solver() const { worker_.wait(); }

 private:
  void go(CalibStep s, hal::Nanos now);
  CalibRunStatus fail(AlarmCode a, CalibFailure why, std::int32_t detail, const char* text, const char* rule = "");
  bool motion_done(const drivers::RobotLink& l, int target) const;
  // A command the robot refused or never acknowledged, or a motion past its timeout.
  bool command_failed(const drivers::RobotLink& l, hal::Nanos now) const;

  const config::CellConfig& cfg_;
  hal::Nanos motion_timeout_;
  CalibrationWorker worker_;
  std::vector<calib::Sample> samples_;  // reserved at construction
  CalibRunFailure failure_{};
  CalibFailure rollback_failure_ = CalibFailure::None;
  CalibStep step_ = CalibStep::Idle;
  bool active_ = false;
  bool sent_ = false;  // this step's command went out
  bool scan_pose_ok_ = false, cut_pose_ok_ = false;
  int i_ = 0, n_ = 0;
  hal::Nanos step_start_ = 0, request_at_ = 0;
  Pose A_, C_;
};

}  // namespace ovicut::app
