// The Cell's calibration mode (spec cell.md, docs/calibration.md): entered at
// Start when requested, run by CalibrationRun inside Execute with the
// interlock table in Mode::Calibration (C1 instead of I2 and I3), left when the
// cell leaves Execute. Any alarm stops the cell (a calibration is never
// resumed); nothing is saved unless the whole run succeeds.
#include "app/cell/cell.hpp"

namespace ovicut::app {

bool Cell::request_calibration(const char** why) {
  if (state_ != State::Stopped && state_ != State::Idle && state_ != State::Complete) {
    if (why != nullptr) *why = "calibration is requested in Stopped, Idle or Complete";
    return false;
  }
  calib_requested_ = true;
  if (why != nullptr) *why = "accepted: the next Start runs the calibration";
  return true;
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
  cutter_cmd_ = false;
  in_cut_window_ = false;
  if (phase_ != Phase::None) set_phase(Phase::None, now);
  enter(State::Execute, now);
}

void Cell::step_calibration(hal::Nanos now) {
  cutter_cmd_ = false;  // C1
  in_cut_window_ = false;
  const CalibIo io{scan_link_, cut_link_, scanner_, in_};
  switch (calib_run_.step(now, io)) {
    case CalibRunStatus::Running:
      break;
    case CalibRunStatus::Done: {
      // Saved (calib.json) and valid: the cell cuts with it from now on.
      const auto& r = calib_run_.result();
      set_calibration(r.X, r.Y, true);
      ++calibrations_done_;
      enter(State::Completing, now);  // both robots are parked: Complete
      break;
    }
    case CalibRunStatus::Failed: {
      const auto& f = calib_run_.failure();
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
