// The Cell's calibration mode (spec cell.md, docs/calibration.md): entered at
// Start when requested, run by CalibrationRun inside Execute with the
// interlock table in Mode::Calibration (C1 instead of I2 and I3), left when the
// cell leaves Execute. Any alarm stops the cell (a calibration is never
// resumed); nothing is saved unless the whole run succeeds.
#include "app/cell/cell.hpp"

namespace ovicut::app {

bool Cell::request_calibration(const char** why) {
  if (!accepts_calibration_request(state_)) {
    if (why != nullptr) *why = "calibration is requested in Stopped, Idle or Complete";
    return false;
  }
  calib_requested_ = true;
  if (why != nullptr) *why = "accepted: the next Start runs the calibration";
  return true;
}

bool Cell::request_calibration_rollback(const char** why) {
  if (!accepts_calibration_request(state_)) {
    if (why != nullptr) *why = "a calibration rollback is requested in Stopped, Idle or Complete";
    return false;
  }
  if (calib_mode_ || calib_requested_ || rollback_pending_ || !calib_run_.start_rollback()) {
    if (why != nullptr) *why = "a calibration or a rollback is under way";
    return false;
  }
  rollback_pending_ = true;
  obs_.on_calibration("rollback requested", 0, 0, now_);
  if (why != nullptr) *why = "accepted: checking calib.json.previous";
  return true;
}

void Cell::step_rollback(hal::Nanos now) {
  if (!rollback_pending_) return;
  switch (calib_run_.poll_rollback()) {
    case CalibRunStatus::Running:
      return;
    case CalibRunStatus::Done: {
      const auto& r = calib_run_.result();
      set_calibration(r.X, r.Y, true);
      calib_expires_ = now + r.valid_for_ns;
      obs_.on_calibration("rolled back to calib.json.previous", 0, 0, now);
      break;
    }
    case CalibRunStatus::Failed:
      obs_.on_calibration("rollback refused", 0, 0, now);
      raise(AlarmCode::CalibrationInvalid, now, static_cast<std::int32_t>(calib_run_.rollback_failure()));
      break;
  }
  rollback_pending_ = false;
}

void Cell::journal_calibration_step(hal::Nanos now) {
  const CalibStep s = calib_run_.step_name();
  const int i = calib_run_.pose_index();
  if (s == calib_step_seen_ && i == calib_pose_seen_) return;
  calib_step_seen_ = s;
  calib_pose_seen_ = i;
  obs_.on_calibration(to_string(s), i, calib_run_.pose_count(), now);
}

void Cell::start_calibration(hal::Nanos now) {
  calib_requested_ = false;  // refused or run: asked for once
  // C1: no carcass on the hook, the cutter off. Refused: the mode does not run.
  if (in_.carcass_present || cutter_cmd_ || safety_.cutter_running()) {
    raise(AlarmCode::InterlockRefused, now, in_.carcass_present ? 1 : 2, "C1");
    if (state_ == State::Starting) enter(State::Stopping, now);  // whatever the reaction
    return;
  }
  if (!calib_run_.start(now)) {
    const auto& f = calib_run_.failure();
    raise(f.alarm, now, f.detail, f.rule);
    if (state_ == State::Starting) enter(State::Stopping, now);
    return;
  }
  calib_mode_ = true;
  calib_step_seen_ = CalibStep::Idle;
  calib_pose_seen_ = -1;
  obs_.on_calibration("calibration started", 0, calib_run_.pose_count(), now);
  cutter_cmd_ = false;
  in_cut_window_ = false;
  if (phase_ != Phase::None) set_phase(Phase::None, now);
  enter(State::Execute, now);
}

void Cell::step_calibration(hal::Nanos now) {
  cutter_cmd_ = false;  // C1
  in_cut_window_ = false;
  const CalibIo io{scan_link_, cut_link_, scanner_, in_};
  const CalibRunStatus st = calib_run_.step(now, io);
  journal_calibration_step(now);
  switch (st) {
    case CalibRunStatus::Running:
      break;
    case CalibRunStatus::Done: {
      // Saved (calib.json) and valid: the cell cuts with it from now on, until
      // its own age limit (the one it replaced may have expired).
      const auto& r = calib_run_.result();
      set_calibration(r.X, r.Y, true);
      calib_expires_ = now + r.valid_for_ns;
      obs_.on_calibration("saved calib.json (the one it replaced: calib.json.previous)", 0, 0, now);
      ++calibrations_done_;
      enter(State::Completing, now);  // both robots are parked: Complete
      break;
    }
    case CalibRunStatus::Failed: {
      const auto& f = calib_run_.failure();
      obs_.on_calibration("calibration failed: nothing saved", 0, 0, now);
      raise(f.alarm, now, f.detail, f.rule);
      if (state_ == State::Execute) enter(State::Stopping, now);  // whatever the reaction
      break;
    }
  }
}

void Cell::end_calibration_mode() {
  if (calib_run_.active()) calib_run_.abandon();
  calib_mode_ = false;
}

}  // namespace ovicut::app
