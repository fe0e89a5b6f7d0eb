#include "app/safety/interlock_mutator.hpp"

#include <cstring>

#include "app/cell/cell.hpp"
#include "app/safety/interlock_mutation.hpp"

namespace ovicut::app {

const InterlockRule* check_except(const Request& r, const InterlockInputs& in, const char* skip) {
  int n = 0;
  const InterlockRule* table = interlock_table(&n);
  for (int i = 0; i < n; ++i) {
    const InterlockRule& rule = table[i];
    if (std::strcmp(rule.id, skip) == 0) continue;
    if (rule.applies(r, in) && !rule.holds(r, in)) return &rule;
  }
  return nullptr;
}

void InterlockMutator::blind(Cell& c) {
  const InterlockMutation* m = c.opt_.mutation;
  if (m == nullptr) return;
  if (m->blind_safety) c.in_.estop_ok = c.in_.guard_ok = true;
  if (m->blind_links) c.in_.terminal_ok = c.in_.scan_link_ok = c.in_.cut_link_ok = true;
  if (m->blind_clamps && c.in_.clamped) {
    // The clamps read closed at pressure whatever the clamp bank says.
    c.in_.clamps_closed = c.in_.clamp_pressure_ok = c.in_.supply_ok = c.in_.clamp_switches_ok = true;
    c.in_.clamps_open = false;
  }
  if (m->blind_links && c.in_.clamped) c.in_.carcass_present = true;  // the last inputs it had
}

bool InterlockMutator::drops(const Cell& c, const char* rule) {
  const InterlockMutation* m = c.opt_.mutation;
  if (m == nullptr) return false;
  // Blind to a cause: nothing that cause raises reaches the state machine
  // (a real controller would notice it through its other alarms too).
  if (m->blind_links && c.safety_.terminal_lost()) return true;
  if (m->blind_clamps && c.in_.clamped) {
    for (int k = 0; k < drivers::ClampBank::kClamps; ++k)
      if (c.clamps_.fault(k) != drivers::ClampFault::None) return true;
  }
  return rule != nullptr && std::strcmp(rule, m->rule) == 0;
}

const InterlockRule* InterlockMutator::gate(const Cell& c, const Request& r) {
  const InterlockMutation* m = c.opt_.mutation;
  return m == nullptr ? check(r, c.in_) : check_except(r, c.in_, m->rule);
}

void InterlockMutator::act(Cell& c, hal::Nanos now) {
  const InterlockMutation* m = c.opt_.mutation;
  if (m == nullptr || c.mutant_acted_ || c.state_ != State::Execute) return;
  const bool due = m->at == Phase::None ? c.calib_mode_ && c.in_.mode == Mode::Calibration
                                        : (c.phase_ == m->at && c.started_ >= m->carcass);
  if (!due) return;
  bool done = true;
  switch (m->act) {
    case MutantAct::None:
      break;
    case MutantAct::CutRobotLeaves:
      done = c.cut_link_.go_calib_pose(0);
      break;
    case MutantAct::ScanRobotLeaves:
      done = c.scan_link_.go_scan_pose(0);
      break;
    case MutantAct::ClampsOpen:
      c.clamps_.command_open();
      break;
    case MutantAct::BothSolenoids:
    case MutantAct::CutterOn:
      c.mutant_outputs_ = true;  // outputs() forces the coils
      break;
    case MutantAct::CutWithoutScan:
      c.set_phase(Phase::Plan, now);  // the clouds in the buffers are the last carcass's
      break;
  }
  c.mutant_acted_ = done;
}

bool InterlockMutator::outputs(Cell& c, drivers::VtOutputs& out) {
  const InterlockMutation* m = c.opt_.mutation;
  if (m == nullptr) return false;
  if (c.mutant_outputs_ && m->act == MutantAct::BothSolenoids) {
    out.clamp_close[0] = out.clamp_open[0] = true;
    c.mutant_outputs_ = false;  // one period
  }
  if (c.mutant_outputs_ && m->act == MutantAct::CutterOn) out.cutter_on = true;
  return std::strcmp(m->rule, "I5") == 0;
}

bool InterlockMutator::skips_retract(const Cell& c) {
  return c.opt_.mutation != nullptr && std::strcmp(c.opt_.mutation->rule, "RT") == 0;
}

}  // namespace ovicut::app
