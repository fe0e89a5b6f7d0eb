#include "app/cell/cell_status.hpp"

namespace ovicut::app {

void fill_status(const Cell& cell, const char* mode, double uptime_s, StatusSnapshot& out) {
  out.set_state(to_string(cell.state()));
  out.set_mode(mode);
  out.set_phase(cell.state() == State::Execute ? cycle_step(cell.phase()) : "");
  out.carcass_id = cell.carcass_id();
  out.clear_alarms();
  for (std::size_t i = 0; i < cell.alarms().size(); ++i) out.add_alarm(to_string(cell.alarms()[i].code));
  out.set_calibration(cell.calibration_status());
  out.carcasses_completed = cell.carcasses_completed();
  out.carcasses_aborted = cell.carcasses_aborted();
  out.cuts_done = static_cast<std::uint64_t>(cell.cuts_done());
  out.alarms_raised = cell.alarms().raised_total();
  out.uptime_s = uptime_s;
  out.last_cycle_time_s = cell.last_cycle_time_s();
  out.valve_terminal_ok = cell.interlock_inputs().terminal_ok ? 1 : 0;
  out.scan_link_ok = cell.interlock_inputs().scan_link_ok ? 1 : 0;
  out.cut_link_ok = cell.interlock_inputs().cut_link_ok ? 1 : 0;
  out.scanner_ok = cell.alarms().active(AlarmCode::ScanFailed) ? 0 : 1;
}

// ControlCommand and Command list the same nine commands in the same order.
Command to_cell_command(int control_command) { return static_cast<Command>(control_command); }

}  // namespace ovicut::app
