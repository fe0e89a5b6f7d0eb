// The carcass cycle of spec cell.md, one phase at a time, inside Execute.
// Each phase sends its command once (command_sent_) and waits for the robot,
// the clamps, the scanner or the planner; a wait that outlasts its limit
// raises the alarm that says which.
#include <algorithm>

#include "app/cell/cell.hpp"

namespace ovicut::app {

void Cell::set_phase(Phase p, hal::Nanos now, int index) {
  phase_ = p;
  phase_index_ = index;
  phase_start_ = now;
  command_sent_ = false;
  obs_.on_phase(p, carcass_id_, index, now);
}

bool Cell::motion_done(const drivers::RobotLink& l) const {
  const auto& s = l.status();
  return s.valid && l.command_state() == drivers::CommandState::Accepted && !s.moving && !s.busy;
}

// A command the robot refused or never acknowledged is an alarm.
bool Cell::check_command(const drivers::RobotLink& l, hal::Nanos now) {
  const auto st = l.command_state();
  if (st == drivers::CommandState::Refused || st == drivers::CommandState::TimedOut) {
    raise(AlarmCode::RobotCommandFailed, now, &l == &scan_link_ ? 1 : 2);
    return false;
  }
  if (motion_timed_out(now)) {
    raise(AlarmCode::RobotCommandFailed, now, &l == &scan_link_ ? 1 : 2);
    return false;
  }
  return true;
}

bool Cell::retract_step() {
  if (!blade_in_ || InterlockMutator::skips_retract(*this)) {
    blade_in_ = false;
    return true;
  }
  if (!retract_sent_) {
    if (!in_.cut_moving) retract_sent_ = cut_link_.retract();
    return false;
  }
  if (motion_done(cut_link_)) {
    blade_in_ = retract_sent_ = false;
    return true;
  }
  return false;
}

void Cell::start_carcass(hal::Nanos now) {
  in_carcass_ = true;
  carcass_start_ = now;
  cuts_done_ = 0;
  fresh_scan_ = false;
  ++started_;
  if (cfg_.carcass_id.source == config::CarcassIdSource::Register) {
    carcass_id_ = vt_in_.carcass_id;
  } else {
    carcass_id_ = next_id_++;
  }
  result_ = CarcassResult{};
  result_.id = carcass_id_;
  obs_.on_carcass_start(carcass_id_, now);
}

void Cell::end_carcass(bool completed, hal::Nanos now) {
  if (!in_carcass_) return;
  in_carcass_ = false;
  result_.completed = completed;
  result_.cuts_done = cuts_done_;
  result_.cycle_time_s = hal::ns_to_s(now - carcass_start_);
  if (completed) {
    last_cycle_s_ = result_.cycle_time_s;
    ++completed_;
  } else {
    ++aborted_;
  }
  fresh_scan_ = false;
  planner_.acknowledge();
  obs_.on_carcass_end(result_, now);
}

void Cell::poll_sterilise(hal::Nanos now) {
  if (!sterilising_) return;
  if (now - sterilise_start_ >= static_cast<hal::Nanos>(cfg_.cutter.steriliser_dwell_s * 1e9) &&
      motion_done(cut_link_) && in_.cut_parked) {
    sterilising_ = false;
    blade_clean_ = true;
  }
}

bool Cell::blade_ready(hal::Nanos now) {
  if (blade_clean_) return true;
  if (!sterilising_ && !in_.cut_moving &&
      cut_link_.sterilise(static_cast<int>(cfg_.cutter.steriliser_dwell_s * 1000.0))) {
    sterilising_ = true;
    sterilise_start_ = now;
  }
  return false;
}

void Cell::step_cycle(hal::Nanos now) {
  const auto n_scans = static_cast<int>(scans_.size());
  switch (phase_) {
    case Phase::None:
    case Phase::WaitCarcass: {
      if (opt_.carcass_limit != 0 && completed_ + aborted_ >= opt_.carcass_limit) {
        if (sterilising_) break;  // the last blade's dwell ends first
        enter(State::Completing, now);
        break;
      }
      if (!in_.carcass_present) {
        if (auto s = after_command(state_, Command::Suspend)) enter(*s, now);
        break;
      }
      // The calibration is checked before every carcass, not only at Start.
      if (!calibration_ok()) {
        raise(AlarmCode::CalibrationInvalid, now, 1);
        break;
      }
      if (in_.estop_ok && in_.guard_ok && robots_parked()) set_phase(Phase::Identify, now);
      break;
    }
    case Phase::Identify:
      start_carcass(now);
      set_phase(Phase::Clamp, now);
      break;
    case Phase::Clamp:
      if (!command_sent_) {
        clamps_.command_close();
        command_sent_ = true;
      }
      if (clamps_.all_closed() && clamps_.pressure_ok()) {
        scan_k_ = 0;
        set_phase(Phase::ScanMove, now, 0);
      }
      break;
    case Phase::ScanMove:
      if (!command_sent_) {
        if (!scan_link_.go_scan_pose(scan_k_)) break;  // busy: try next period; refused: alarm raised
        command_sent_ = true;
        break;
      }
      if (!check_command(scan_link_, now)) break;
      if (motion_done(scan_link_) && scan_link_.status().in_position) set_phase(Phase::ScanSettle, now, scan_k_);
      break;
    case Phase::ScanSettle:
      if (now - phase_start_ >= static_cast<hal::Nanos>(cfg_.scan.hold_s * 1e9)) {
        const auto& s = scan_link_.status();
        if (!s.flange_valid) {
          if (!command_sent_) command_sent_ = scan_link_.request_pose();
          if (now - phase_start_ > static_cast<hal::Nanos>(cfg_.scan.hold_s * 1e9) + hal::ms_to_ns(2000)) {
            raise(AlarmCode::RobotCommandFailed, now, 1);
          }
          break;
        }
        flange_[static_cast<std::size_t>(scan_k_)] = s.flange;  // reported at standstill, not commanded
        set_phase(Phase::ScanAcquire, now, scan_k_);
      }
      break;
    case Phase::ScanAcquire: {
      if (!command_sent_) {
        if (!scanner_.trigger(scans_[static_cast<std::size_t>(scan_k_)])) break;
        command_sent_ = true;
        break;
      }
      const auto st = scanner_.poll();
      if (st == hal::ScanState::Ready) {
        scanner_.acknowledge();
        ++scan_k_;
        if (scan_k_ < n_scans) {
          set_phase(Phase::ScanMove, now, scan_k_);
        } else {
          set_phase(Phase::ScanPark, now);
        }
      } else if (st == hal::ScanState::Failed || now - phase_start_ > scan_acquire_timeout()) {
        // The reason is the scanner's until acknowledge() frees it.
        const char* why =
            st == hal::ScanState::Failed ? scanner_.failure_reason() : "no scan within the cell's timeout";
        raise(AlarmCode::ScanFailed, now, scan_k_, "", why);
        scanner_.acknowledge();
      }
      break;
    }
    case Phase::ScanPark:
      if (!command_sent_) {
        if (!scan_link_.park()) break;
        command_sent_ = true;
        break;
      }
      if (!check_command(scan_link_, now)) break;
      if (motion_done(scan_link_) && in_.scan_parked) {
        fresh_scan_ = true;  // I8: this carcass has been scanned
        set_phase(Phase::Plan, now);
      }
      break;
    case Phase::Plan: {
      if (!command_sent_) {
        PlanJob job;
        job.scans = std::span<const cloud::PointCloud>(scans_.data(), scans_.size());
        job.flange = std::span<const Pose>(flange_.data(), flange_.size());
        job.X = X_;
        job.Y = Y_;
        job.carcass_id = carcass_id_;
        if (!planner_.submit(job)) break;
        command_sent_ = true;
        break;
      }
      const auto st = planner_.poll();
      if (st == PlanStatus::Done) {
        obs_.on_plan(carcass_id_, planner_.summary(), true, "");
        // Cuts already done before a hold are not run again.
        cut_run_order_ = std::min(cuts_done_, planner_.cut_count());
        if (cut_run_order_ >= planner_.cut_count()) {
          set_phase(Phase::CutterPark, now);
        } else {
          set_phase(Phase::CutTransit, now, planner_.cut_id(cut_run_order_));
        }
      } else if (st == PlanStatus::Failed) {
        obs_.on_plan(carcass_id_, planner_.summary(), false, planner_.error());
        raise(AlarmCode::PlanRejected, now);
      }
      break;
    }
    case Phase::CutTransit:
    case Phase::CutRun: {
      const bool run = phase_ == Phase::CutRun;
      const int path_id = 2 * cut_run_order_ + (run ? 1 : 0);
      if (!command_sent_) {
        // Before a carcass's first cut the blade is sterilised since the last
        // carcass's cuts (its dwell overlapped this carcass's arrival and scan).
        if (!run && cuts_done_ == 0 && !blade_ready(now)) {
          if (sterilising_) (void)check_command(cut_link_, now);  // a refused Sterilise is an alarm
          break;
        }
        // Download, wait for its acknowledgement, then run.
        if (cut_link_.download_state() != drivers::DownloadState::Sending &&
            !(cut_link_.download_state() == drivers::DownloadState::Acked && cut_link_.download_path_id() == path_id)) {
          const auto pts = run ? planner_.path(cut_run_order_) : planner_.transit(cut_run_order_);
          if (!cut_link_.download_path(path_id, pts)) raise(AlarmCode::PathRejected, now, path_id);
          break;
        }
        if (cut_link_.download_state() == drivers::DownloadState::Rejected) {
          raise(AlarmCode::PathRejected, now, path_id);
          break;
        }
        if (cut_link_.download_state() != drivers::DownloadState::Acked) {
          if (motion_timed_out(now)) raise(AlarmCode::PathRejected, now, path_id);
          break;
        }
        if (!cut_link_.run_path(path_id)) break;
        command_sent_ = true;
        blade_in_ = blade_in_ || run;  // until the path's end or a retract
        if (run) blade_clean_ = false;
        break;
      }
      if (!check_command(cut_link_, now)) break;
      if (motion_done(cut_link_) && cut_link_.status().path_done) {
        if (run) {
          blade_in_ = false;  // at the retract pose
          ++cuts_done_;
          obs_.on_cut_done(carcass_id_, planner_.cut_id(cut_run_order_), now);
          set_phase(Phase::CutSpinDown, now, planner_.cut_id(cut_run_order_));
        } else {
          set_phase(Phase::CutSpinUp, now, planner_.cut_id(cut_run_order_));
        }
      }
      break;
    }
    case Phase::CutSpinUp:
      in_cut_window_ = true;  // at the approach (I9)
      in_.in_cut_window = true;
      cutter_cmd_ = true;
      if (safety_.cutter_running()) {
        set_phase(Phase::CutRun, now, planner_.cut_id(cut_run_order_));
      } else if (now - phase_start_ > hal::ms_to_ns(cfg_.cutter.spin_up_ms) + hal::ms_to_ns(cfg_.safety.debounce_ms)) {
        raise(AlarmCode::CutterFault, now, 1);
      }
      break;
    case Phase::CutSpinDown:
      cutter_cmd_ = false;  // at the retract
      in_cut_window_ = false;
      if (!safety_.cutter_running() || now - phase_start_ > hal::ms_to_ns(cfg_.cutter.spin_up_ms)) {
        ++cut_run_order_;
        if (cut_run_order_ < planner_.cut_count()) {
          set_phase(Phase::CutTransit, now, planner_.cut_id(cut_run_order_));
        } else {
          set_phase(Phase::CutterPark, now);
        }
      }
      break;
    case Phase::CutterPark:
      if (!command_sent_) {
        if (!cut_link_.park()) break;
        command_sent_ = true;
        break;
      }
      if (!check_command(cut_link_, now)) break;
      if (motion_done(cut_link_) && in_.cut_parked) set_phase(Phase::Sterilise, now);
      break;
    case Phase::Sterilise:
      // The dwell is not waited for here: once the robot has taken the
      // command it dwells at the park (in its safe zone) while the clamps
      // open and the next carcass arrives; poll_sterilise() sees it end and
      // the next carcass's first transit waits for it (blade_ready()).
      if (!command_sent_) {
        if (!cut_link_.sterilise(static_cast<int>(cfg_.cutter.steriliser_dwell_s * 1000.0))) break;
        command_sent_ = true;
        break;
      }
      if (!check_command(cut_link_, now)) break;
      if (cut_link_.command_state() == drivers::CommandState::Accepted) {
        sterilising_ = true;
        sterilise_start_ = phase_start_;
        set_phase(Phase::Unclamp, now);
      }
      break;
    case Phase::Unclamp:
      if (!command_sent_) {
        clamps_.command_open();
        command_sent_ = true;
      }
      if (clamps_.all_open()) {
        end_carcass(true, now);  // a carcass's cycle ends when its clamps are open again
        set_phase(Phase::Release, now);
      }
      break;
    case Phase::Release:
      if (opt_.ignore_carcass_release || !in_.carcass_present) set_phase(Phase::WaitCarcass, now);
      break;
    case Phase::Recover:
      // After Unhold: both robots back to their safe zones, one at a time.
      cutter_cmd_ = false;
      in_cut_window_ = false;
      if (!in_.cut_parked) {
        if (!retract_step()) break;  // out of the carcass before any joint move
        if (!in_.cut_moving && !in_.scan_moving && (!command_sent_ || motion_done(cut_link_))) {
          command_sent_ = cut_link_.park();
        }
        break;
      }
      if (!in_.scan_parked) {
        if (!in_.scan_moving) (void)scan_link_.park();
        break;
      }
      if (!in_carcass_) {
        set_phase(Phase::WaitCarcass, now);
      } else if (cuts_done_ > 0 && cuts_done_ >= planner_.cut_count()) {
        // Held after its last cut: nothing is left to scan or cut. Clamping
        // a cut carcass again and scanning it would cost a whole scan and
        // find pieces, not a carcass. The blade is sterilised again (a held
        // dwell does not count), then the clamps open.
        set_phase(Phase::CutterPark, now);
      } else if (clamps_.all_closed() && clamps_.pressure_ok()) {
        // Whatever happened during the hold, the carcass is scanned again.
        planner_.acknowledge();
        scan_k_ = 0;
        set_phase(Phase::ScanMove, now, 0);
      } else {
        set_phase(Phase::Clamp, now);
      }
      break;
  }
}

hal::Nanos Cell::scan_acquire_timeout() const {
  const int captures = cfg_.scanner.transport == config::ScannerTransport::Genicam ? 1 + cfg_.scanner.frame_retries : 1;
  return hal::ms_to_ns(cfg_.scanner.trigger_timeout_ms) * captures;
}

}  // namespace ovicut::app
