#include "app/calibration/calibration_run.hpp"

#include <algorithm>

#include "algo/calib/paper.hpp"

namespace ovicut::app {

const char* to_string(CalibStep s) {
  switch (s) {
    case CalibStep::Idle:
      return "calib_idle";
    case CalibStep::CutMove:
      return "calib_cut_move";
    case CalibStep::ScanMove:
      return "calib_scan_move";
    case CalibStep::Settle:
      return "calib_settle";
    case CalibStep::Poses:
      return "calib_poses";
    case CalibStep::Measure:
      return "calib_measure";
    case CalibStep::ScanPark:
      return "calib_scan_park";
    case CalibStep::CutPark:
      return "calib_cut_park";
    case CalibStep::Solve:
      return "calib_solve";
    case CalibStep::Done:
      return "calib_done";
  }
  return "?";
}

namespace {
std::size_t sample_capacity(const config::CellConfig& cfg) {
  return std::min(static_cast<std::size_t>(std::max(0, cfg.capacity.max_calibration_samples)), calib::kMaxSamples);
}
}  // namespace

CalibrationRun::CalibrationRun(const config::CellConfig& cfg, std::string file, hal::Nanos motion_timeout)
    : cfg_(cfg), motion_timeout_(motion_timeout), worker_(cfg.calibration, sample_capacity(cfg), std::move(file)) {
  samples_.reserve(sample_capacity(cfg));
}

const char* CalibrationRun::pose_list_problem() const {
  const auto& c = cfg_.calibration;
  const std::size_t n = c.scan_robot_poses.size();
  if (n == 0) return "no calibration poses configured ([calibration] scan_robot_poses_deg is empty)";
  if (c.cut_robot_poses.size() != n) return "the two robots' calibration pose lists differ in length";
  if (n > samples_.capacity()) return "more calibration pose pairs than capacity.max_calibration_samples";
  const std::size_t need =
      c.method == "paper" ? calib::min_samples_paper(calib::PaperInit::Identity) : calib::kMinSamplesRobust;
  if (n < need) return "fewer calibration pose pairs than the calibration method needs (robust: 10, paper: 3)";
  return nullptr;
}

bool CalibrationRun::start(hal::Nanos now) {
  failure_ = CalibRunFailure{};
  samples_.clear();
  i_ = 0;
  n_ = 0;
  if (const char* why = pose_list_problem()) {
    (void)fail(AlarmCode::CalibrationInvalid, CalibFailure::BadPoseList,
               static_cast<std::int32_t>(CalibFailure::BadPoseList), why);
    return false;
  }
  n_ = static_cast<int>(cfg_.calibration.scan_robot_poses.size());
  worker_.acknowledge();
  active_ = true;
  go(CalibStep::CutMove, now);
  return true;
}

void CalibrationRun::abandon() {
  active_ = false;
  step_ = CalibStep::Idle;
}

bool CalibrationRun::start_rollback() {
  if (active_) return false;
  rollback_failure_ = CalibFailure::None;
  return worker_.submit_rollback();
}

CalibRunStatus CalibrationRun::poll_rollback() {
  switch (worker_.poll()) {
    case CalibSolveState::Idle:
    case CalibSolveState::Busy:
      return CalibRunStatus::Running;
    case CalibSolveState::Done:
      worker_.acknowledge();
      return CalibRunStatus::Done;
    case CalibSolveState::Failed:
      rollback_failure_ = worker_.failure();
      worker_.acknowledge();
      return CalibRunStatus::Failed;
  }
  return CalibRunStatus::Running;
}

void CalibrationRun::go(CalibStep s, hal::Nanos now) {
  step_ = s;
  step_start_ = now;
  sent_ = false;
  scan_pose_ok_ = cut_pose_ok_ = false;
}

CalibRunStatus CalibrationRun::fail(AlarmCode a, CalibFailure why, std::int32_t detail, const char* text,
                                    const char* rule) {
  failure_ = CalibRunFailure{a, why, detail, rule, text};
  active_ = false;
  step_ = CalibStep::Idle;
  return CalibRunStatus::Failed;
}

bool CalibrationRun::motion_done(const drivers::RobotLink& l, int target) const {
  const auto& s = l.status();
  return s.valid && l.command_state() == drivers::CommandState::Accepted && !s.moving && !s.busy && s.in_position &&
         s.target == static_cast<std::uint8_t>(target);
}

bool CalibrationRun::command_failed(const drivers::RobotLink& l, hal::Nanos now) const {
  const auto st = l.command_state();
  return st == drivers::CommandState::Refused || st == drivers::CommandState::TimedOut ||
         now - step_start_ > motion_timeout_;
}

CalibRunStatus CalibrationRun::step(hal::Nanos now, const CalibIo& io) {
  if (!active_) return failure_.reason == CalibFailure::None ? CalibRunStatus::Done : CalibRunStatus::Failed;
  // C1: no carcass on the hook while calibrating.
  if (io.in.carcass_present) {
    return fail(AlarmCode::InterlockRefused, CalibFailure::SampleFailed, 0, "carcass on the hook during calibration",
                "C1");
  }
  switch (step_) {
    case CalibStep::Idle:
    case CalibStep::Done:
      break;
    case CalibStep::CutMove:
      // The scanning robot stands parked while the cutting robot presents the target.
      if (!sent_) {
        if (!io.in.scan_parked || io.in.scan_moving) break;
        if (!io.cut.go_calib_pose(i_)) break;  // busy: next period; refused: the gate raised it
        sent_ = true;
        break;
      }
      if (command_failed(io.cut, now))
        return fail(AlarmCode::RobotCommandFailed, CalibFailure::SampleFailed, 2, "cutting robot calibration pose");
      if (motion_done(io.cut, i_)) go(CalibStep::ScanMove, now);
      break;
    case CalibStep::ScanMove:
      // The cutting robot stands still while the scanning robot moves.
      if (!sent_) {
        if (io.in.cut_moving) break;
        if (!io.scan.go_calib_pose(i_)) break;
        sent_ = true;
        break;
      }
      if (command_failed(io.scan, now))
        return fail(AlarmCode::RobotCommandFailed, CalibFailure::SampleFailed, 1, "scanning robot calibration pose");
      if (motion_done(io.scan, i_)) go(CalibStep::Settle, now);
      break;
    case CalibStep::Settle:
      if (now - step_start_ >= static_cast<hal::Nanos>(cfg_.scan.hold_s * 1e9)) {
        go(CalibStep::Poses, now);
        request_at_ = now;
      }
      break;
    case CalibStep::Poses: {
      // Both flange poses as reported at standstill after this request.
      if (!scan_pose_ok_) {
        const auto& s = io.scan.status();
        if (s.flange_valid && s.flange_stamp > request_at_) {
          A_ = s.flange;
          scan_pose_ok_ = true;
        }
      }
      if (!cut_pose_ok_) {
        const auto& s = io.cut.status();
        if (s.flange_valid && s.flange_stamp > request_at_) {
          C_ = s.flange;
          cut_pose_ok_ = true;
        }
      }
      if (!sent_) {
        // One request per link; a busy link is asked again next period.
        const bool a =
            scan_pose_ok_ || io.scan.command_state() == drivers::CommandState::Pending || io.scan.request_pose();
        const bool c =
            cut_pose_ok_ || io.cut.command_state() == drivers::CommandState::Pending || io.cut.request_pose();
        sent_ = a && c;
      }
      if (scan_pose_ok_ && cut_pose_ok_) {
        go(CalibStep::Measure, now);
      } else if (now - step_start_ > hal::ms_to_ns(2000)) {
        return fail(AlarmCode::RobotCommandFailed, CalibFailure::SampleFailed, scan_pose_ok_ ? 2 : 1,
                    "no flange pose reported at standstill");
      }
      break;
    }
    case CalibStep::Measure: {
      if (!sent_) {
        if (!io.scanner.trigger_target()) break;
        sent_ = true;
        break;
      }
      const auto st = io.scanner.poll();
      if (st == hal::ScanState::Ready) {
        samples_.push_back(calib::Sample{A_, io.scanner.target(), C_});  // reserved: no allocation
        io.scanner.acknowledge();
        go(CalibStep::ScanPark, now);
      } else if (st == hal::ScanState::Failed || now - step_start_ > hal::ms_to_ns(cfg_.scanner.trigger_timeout_ms)) {
        io.scanner.acknowledge();
        return fail(AlarmCode::ScanFailed, CalibFailure::SampleFailed, i_, "the scanner did not measure the target");
      }
      break;
    }
    case CalibStep::ScanPark:
      // The scanning robot parks before the cutting robot moves again.
      if (!sent_) {
        if (!io.scan.park()) break;
        sent_ = true;
        break;
      }
      if (command_failed(io.scan, now))
        return fail(AlarmCode::RobotCommandFailed, CalibFailure::SampleFailed, 1, "scanning robot park");
      if (motion_done(io.scan, 0) && io.in.scan_parked) {
        ++i_;
        go(i_ < n_ ? CalibStep::CutMove : CalibStep::CutPark, now);
      }
      break;
    case CalibStep::CutPark:
      if (!sent_) {
        if (io.in.scan_moving) break;
        if (!io.cut.park()) break;
        sent_ = true;
        break;
      }
      if (command_failed(io.cut, now))
        return fail(AlarmCode::RobotCommandFailed, CalibFailure::SampleFailed, 2, "cutting robot park");
      if (motion_done(io.cut, 0) && io.in.cut_parked) go(CalibStep::Solve, now);
      break;
    case CalibStep::Solve: {
      if (!sent_) {
        if (!worker_.submit(std::span<const calib::Sample>(samples_.data(), samples_.size()))) break;
        sent_ = true;
        break;
      }
      const auto st = worker_.poll();
      if (st == CalibSolveState::Done) {
        worker_.acknowledge();
        active_ = false;
        step_ = CalibStep::Done;
        return CalibRunStatus::Done;
      }
      if (st == CalibSolveState::Failed) {
        worker_.acknowledge();
        const CalibFailure why = worker_.failure();
        return fail(why == CalibFailure::SaveFailed ? AlarmCode::CalibrationFailed : AlarmCode::CalibrationInvalid, why,
                    static_cast<std::int32_t>(why), worker_.error());
      }
      break;
    }
  }
  return CalibRunStatus::Running;
}

}  // namespace ovicut::app
