#pragma once
// Cell: the controller of one cutting cell. One call of step() is one control
// period: read the inputs (valve terminal image, robot links, scanner, plan
// service), judge the alarms and the PackML state, sequence the carcass cycle,
// check every output against the interlock table, write the outputs.
//
// The Cell is the robot links' CommandGate: no motion command leaves a link
// without passing the table (interlocks.hpp), and the valve terminal's coils
// are filtered the same way before set_outputs(). A refused output raises
// INTERLOCK_REFUSED and never reaches the bus.
//
// Memory: the Cell and its drivers reserve everything at construction; step()
// allocates nothing (tests prove it over whole carcass cycles). The buffers for
// the scans live in the Cell (capacity from the configuration). Events go to a
// CellObserver on the cycle's thread, which must not block (the journal and the
// status publisher are lock-free queues).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "app/calibration/calibration_run.hpp"
#include "app/safety/alarms.hpp"
#include "app/safety/interlocks.hpp"
#include "app/cell/packml.hpp"
#include "app/cell/phases.hpp"
#include "app/cell/plan_service.hpp"
#include "app/safety/interlock_mutation.hpp"
#include "app/safety/interlock_mutator.hpp"
#include "config/cell_config.hpp"
#include "drivers/clamp_bank/clamp_bank.hpp"
#include "drivers/robot_link/robot_link.hpp"
#include "drivers/safety/safety_inputs.hpp"
#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "hal/scanner.hpp"

namespace ovicut::app {

struct CarcassResult {
  std::uint32_t id = 0;
  bool completed = false;
  int cuts_done = 0;
  std::array<AlarmCode, 8> alarms{};
  int alarm_count = 0;
  double cycle_time_s = 0;
};

// Told everything the journal, the status file and the simulator report need.
struct CellObserver {
  virtual ~CellObserver() = default;
  virtual void on_state(State from, State to, hal::Nanos now) = 0;
  virtual void on_phase(Phase p, std::uint32_t carcass, int index, hal::Nanos now) = 0;
  // rule: interlock id or ""; reason: what the device said (a failed scan's
  // cause), or "". Both valid for the call only.
  virtual void on_alarm(const Alarm& a, const char* rule, const char* reason) = 0;
  virtual void on_carcass_start(std::uint32_t carcass, hal::Nanos now) = 0;
  virtual void on_plan(std::uint32_t carcass, const PlanSummary& s, bool ok, const char* error) = 0;
  virtual void on_cut_done(std::uint32_t carcass, int cut_id, hal::Nanos now) = 0;
  virtual void on_carcass_end(const CarcassResult& r, hal::Nanos now) = 0;
  // The calibration mode's steps and a rollback's outcome (journal record
  // "calibration"): `what` a static text, index the pose pair (or 0).
  virtual void on_calibration(const char* what, int index, int count, hal::Nanos now) {
    (void)what, (void)index, (void)count, (void)now;
  }
};

struct CellOptions {
  // 0: run forever (a real cell); N: Execute completes after N carcasses.
  std::uint32_t carcass_limit = 0;
  // An external valve terminal presents the next carcass at once (interfaces.md).
  bool ignore_carcass_release = false;
  // A robot motion not finished within this raises ROBOT_COMMAND_FAILED.
  hal::Nanos motion_timeout = hal::ms_to_ns(60'000);
  // Calibration mode (cell_calibration.cpp): the first Start runs it instead
  // of production; where it saves calib.json ("": [calibration] file).
  bool calibrate = false;
  std::string calibration_file;
  // Mutation tests only: a deliberately broken controller (interlock_mutation.hpp).
  const InterlockMutation* mutation = nullptr;
};

class Cell final : public drivers::CommandGate {
 public:
  Cell(const config::CellConfig& cfg, drivers::ValveTerminal& vt, hal::CanBus& scan_bus, hal::CanBus& cut_bus,
       hal::Scanner& scanner, PlanService& planner, CellObserver& observer, const CellOptions& opt = {});
  // Start-up, once, before the first step: configures the drivers the cell
  // owns (the clamp bank, the two robot links). The valve terminal is
  // configured by its owner.
  Expected<void, drivers::DriverError> configure();

  void step(hal::Nanos now);

  // Operator command (ctl). False with a reason when the state table refuses it.
  bool command(Command c, const char** why = nullptr);

  // The calibration the cell cuts with; invalid: production is refused.
  void set_calibration(const Pose& X, const Pose& Y, bool valid);
  [[nodiscard]] const Pose& calibration_X() const { return X_; }
  [[nodiscard]] bool calibration_usable() const { return calibration_ok(); }
  // When (this clock) the calibration passes its age limit: checked before
  // every carcass, so the carcass being cut finishes and the next is refused
  // with CALIBRATION_INVALID.
  void set_calibration_expiry(hal::Nanos at) { calib_expires_ = at; }
  // "valid", or why production is refused (the status shows it).
  [[nodiscard]] const char* calibration_status() const;
  // After a restart with a carcass in the cell (journal): start Aborted, the
  // carcass state unknown; Clear and a new scan are required before any cut (I8).
  void recover_unknown_carcass(std::uint32_t carcass_id);
  // The counter resumes after the journal's last carcass.
  void set_next_carcass_id(std::uint32_t id) { next_id_ = id; }

  // Calibration mode (cell_calibration.cpp): the next Start runs the
  // calibration (C1 instead of I2/I3) instead of production, then the cell
  // completes; false in states other than Stopped, Idle, Complete.
  bool request_calibration(const char** why = nullptr);
  // Back to the calibration that calib.json replaced (calib.json.previous),
  // after it passes the validity check, off the cycle's thread; in Stopped,
  // Idle or Complete, outside the calibration mode. The outcome is journaled;
  // a refused rollback raises CALIBRATION_INVALID and changes nothing.
  bool request_calibration_rollback(const char** why = nullptr);
  [[nodiscard]] bool rollback_pending() const { return rollback_pending_; }
  [[nodiscard]] bool calibration_requested() const { return calib_requested_; }
  // In calibration mode: from its Start until the cell leaves Execute.
  [[nodiscard]] bool calibrating() const { return calib_mode_; }
  [[nodiscard]] const CalibrationRun& calibration_run() const { return calib_run_; }
  // Calibrations this cell has completed (saved and taken into use).
  [[nodiscard]] std::uint32_t calibrations_done() const { return calibrations_done_; }

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] Phase phase() const { return phase_; }
  // The phase's scan pose or cut id (as on_phase gave it; -1 for none).
  [[nodiscard]] int phase_index() const { return phase_index_; }
  [[nodiscard]] std::uint32_t carcass_id() const { return carcass_id_; }
  [[nodiscard]] const AlarmList& alarms() const { return alarms_; }
  [[nodiscard]] const InterlockInputs& interlock_inputs() const { return in_; }
  [[nodiscard]] std::uint32_t carcasses_completed() const { return completed_; }
  [[nodiscard]] std::uint32_t carcasses_aborted() const { return aborted_; }
  [[nodiscard]] std::uint64_t refused_outputs() const { return refused_; }
  [[nodiscard]] int cuts_done() const { return cuts_done_; }
  // The last completed carcass's cycle time (0 before the first).
  [[nodiscard]] double last_cycle_time_s() const { return last_cycle_s_; }
  [[nodiscard]] bool cutter_commanded() const { return cutter_cmd_; }
  [[nodiscard]] const drivers::RobotLink& scan_link() const { return scan_link_; }
  [[nodiscard]] const drivers::RobotLink& cut_link() const { return cut_link_; }
  [[nodiscard]] const drivers::ClampBank& clamps() const { return clamps_; }
  [[nodiscard]] const drivers::SafetyInputs& safety() const { return safety_; }
  [[nodiscard]] bool fresh_scan() const { return fresh_scan_; }
  // A Sterilise dwell is running (it overlaps the next carcass).
  [[nodiscard]] bool sterilising() const { return sterilising_; }
  // Both robots stopped and the cutter off, whatever the state (shutdown).
  void stop_robots_and_cutter() { stop_motion(); }
  // Ends the current carcass as aborted (simulator: nobody answers a Hold).
  void abandon_carcass(hal::Nanos now);

  // CommandGate: every robot command but Stop.
  bool permit(const drivers::RobotLink& link, drivers::RobotCommand cmd, int arg) override;

 private:
  friend struct InterlockMutator;  // the mutation tests' hooks (app/safety)
  void read_inputs(hal::Nanos now);
  void judge_alarms(hal::Nanos now);
  void raise(AlarmCode c, hal::Nanos now, std::int32_t detail = 0, const char* rule = "", const char* reason = "");
  void apply_reaction(Reaction r);
  void stop_motion();
  void step_state(hal::Nanos now);
  void enter(State s, hal::Nanos now);
  void step_cycle(hal::Nanos now);
  void set_phase(Phase p, hal::Nanos now, int index = 0);
  // How long scan_acquire waits for the scanner: its trigger timeout, once
  // per capture a GenICam camera may take (an incomplete frame is
  // triggered again, [scanner] frame_retries).
  [[nodiscard]] hal::Nanos scan_acquire_timeout() const;
  void write_outputs(hal::Nanos now);
  bool robots_parked() const;
  bool robots_still() const;
  bool motion_done(const drivers::RobotLink& l) const;
  bool motion_timed_out(hal::Nanos now) const { return now - phase_start_ > opt_.motion_timeout; }
  bool check_command(const drivers::RobotLink& l, hal::Nanos now);
  // A cut interrupted with the blade in the carcass: Retract, then done (true).
  bool retract_step();
  void start_carcass(hal::Nanos now);
  void end_carcass(bool completed, hal::Nanos now);
  bool calibration_ok() const { return calib_valid_ && now_ < calib_expires_; }
  // cell_calibration.cpp
  void start_calibration(hal::Nanos now);
  void step_calibration(hal::Nanos now);
  void end_calibration_mode();
  void step_rollback(hal::Nanos now);
  void journal_calibration_step(hal::Nanos now);

  const config::CellConfig& cfg_;
  CellOptions opt_;
  drivers::ValveTerminal& vt_;
  hal::Scanner& scanner_;
  PlanService& planner_;
  CellObserver& obs_;
  drivers::ClampBank clamps_;
  drivers::SafetyInputs safety_;
  drivers::RobotLink scan_link_;
  drivers::RobotLink cut_link_;

  State state_ = State::Stopped;
  Phase phase_ = Phase::None;
  hal::Nanos now_ = 0, phase_start_ = 0, state_start_ = 0, carcass_start_ = 0;
  int phase_index_ = -1;
  drivers::VtInputs vt_in_{};
  InterlockInputs in_{};
  AlarmList alarms_;
  bool cutter_cmd_ = false;
  bool in_cut_window_ = false;
  bool fresh_scan_ = false;
  bool calib_valid_ = false;
  hal::Nanos calib_expires_ = INT64_MAX;
  Pose X_, Y_;
  bool in_carcass_ = false;
  bool command_sent_ = false;  // the current phase's robot command went out
  bool clamp_commanded_ = false;
  std::uint32_t next_id_ = 1;
  std::uint32_t carcass_id_ = 0;
  std::uint32_t completed_ = 0, aborted_ = 0, started_ = 0;
  std::uint64_t refused_ = 0;
  int scan_k_ = 0;
  int cut_i_ = 0;
  int cuts_done_ = 0;
  double last_cycle_s_ = 0;
  int cut_run_order_ = 0;  // index into the plan's cuts
  bool plan_submitted_ = false;
  bool resume_scan_ = false;  // after Unhold: scan again
  bool hold_requested_ = false;
  std::vector<cloud::PointCloud> scans_;  // reserved at construction
  std::vector<Pose> flange_;
  CarcassResult result_{};
  CalibrationRun calib_run_;  // after the links and the scanner it uses
  bool calib_requested_ = false;
  bool calib_mode_ = false;  // the interlock table's Mode::Calibration
  std::uint32_t calibrations_done_ = 0;
  bool mutant_acted_ = false, mutant_outputs_ = false;  // InterlockMutator
  bool rollback_pending_ = false;
  CalibStep calib_step_seen_ = CalibStep::Idle;  // the last step journaled
  int calib_pose_seen_ = -1;
  bool blade_in_ = false;  // a cut path was started and has not reached its retract
  bool retract_sent_ = false;
  // The blade's sterilisation overlaps the next carcass (docs/cell.md,
  // "Throughput"): the dwell runs at the park while the clamps open, the next
  // carcass hangs, is clamped and scanned; the next cut waits for it.
  bool sterilising_ = false;  // a Sterilise dwell is running
  bool blade_clean_ = true;   // sterilised since the last cut (assumed at start)
  hal::Nanos sterilise_start_ = 0;
  void poll_sterilise(hal::Nanos now);
  bool blade_ready(hal::Nanos now);  // sterilised; sends the Sterilise when it is not
};

}  // namespace ovicut::app
