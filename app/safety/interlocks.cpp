#include "app/safety/interlocks.hpp"

namespace ovicut::app {
namespace {

using R = Request;
using In = InterlockInputs;

bool is_motion(const R& r, const In&) { return r.kind == RequestKind::RobotMotion || r.kind == RequestKind::CutPath; }
bool leaves_safe_zone(const R& r, const In& in, Robot who) {
  return in.mode == Mode::Production && is_motion(r, in) && r.robot == who && !r.toward_safe_zone;
}

// I1: no motion while the E-stop chain or the guard is not healthy or unknown.
bool i1_holds(const R&, const In& in) { return in.terminal_ok && in.estop_ok && in.guard_ok; }

// I2: the cutting robot leaves its safe zone only with both clamps closed,
// pressure above its minimum, and the scanning robot parked.
bool i2_applies(const R& r, const In& in) { return leaves_safe_zone(r, in, Robot::Cutting); }
bool i2_holds(const R&, const In& in) {
  return in.clamps_closed && in.clamp_pressure_ok && in.supply_ok && in.scan_parked && !in.scan_moving;
}

// I3: the scanning robot leaves its safe zone only while the cutting robot is parked.
bool i3_applies(const R& r, const In& in) { return leaves_safe_zone(r, in, Robot::Scanning); }
bool i3_holds(const R&, const In& in) { return in.cut_parked && !in.cut_moving; }

// I4: a clamp opens only while the cutting robot is parked.
bool i4_applies(const R& r, const In&) { return r.kind == RequestKind::ClampOpen; }
bool i4_holds(const R&, const In& in) { return in.cut_parked && !in.cut_moving; }

// I5: never both solenoids of one valve.
bool i5_applies(const R& r, const In&) { return r.kind == RequestKind::BothSolenoids; }
bool never(const R&, const In&) { return false; }

// I6: heartbeat lost or terminal unreachable: no motion, no cutter.
bool i6_applies(const R& r, const In& in) { return is_motion(r, in) || r.kind == RequestKind::CutterOn; }
bool i6_holds(const R&, const In& in) { return in.terminal_ok && in.scan_link_ok && in.cut_link_ok; }

// I7: while clamped, pressure, supply and switches must be right for motion and cutter.
bool i7_applies(const R& r, const In& in) {
  return in.clamped && (is_motion(r, in) || r.kind == RequestKind::CutterOn) && !r.toward_safe_zone;
}
bool i7_holds(const R&, const In& in) { return in.clamp_pressure_ok && in.supply_ok && in.clamp_switches_ok; }

// I8: no cut without a scan since the last abort or restart.
bool i8_applies(const R& r, const In& in) { return in.mode == Mode::Production && r.kind == RequestKind::CutPath; }
bool i8_holds(const R&, const In& in) { return in.fresh_scan; }

// I9: the cutter only from a cut's approach to its retract, with I2's conditions.
bool i9_applies(const R& r, const In& in) { return in.mode == Mode::Production && r.kind == RequestKind::CutterOn; }
bool i9_holds(const R&, const In& in) {
  return in.mode == Mode::Production && in.in_cut_window && in.clamps_closed && in.clamp_pressure_ok && in.supply_ok &&
         in.scan_parked && !in.scan_moving && !in.cutter_fault && in.estop_ok && in.guard_ok;
}

// C1: calibration with no carcass, the cutter off, one robot moving at a time.
bool c1_applies(const R& r, const In& in) {
  return in.mode == Mode::Calibration && (is_motion(r, in) || r.kind == RequestKind::CutterOn ||
                                          r.kind == RequestKind::ClampClose || r.kind == RequestKind::ClampOpen);
}
bool c1_holds(const R& r, const In& in) {
  if (r.kind == RequestKind::CutterOn || r.kind == RequestKind::CutPath) return false;
  if (r.kind == RequestKind::ClampClose || r.kind == RequestKind::ClampOpen) return !in.carcass_present;
  if (in.carcass_present) return false;
  const bool other_moving = r.robot == Robot::Scanning ? in.cut_moving : in.scan_moving;
  return !other_moving;
}

bool i1_applies(const R& r, const In& in) { return is_motion(r, in); }

constexpr InterlockRule kTable[] = {
    {"I1", "no robot motion command while the E-stop chain or the guard is not healthy, or their state is unknown",
     i1_applies, i1_holds},
    {"I2",
     "the cutting robot moves out of its safe zone only while both clamps read closed, pressure is above its minimum, "
     "and the scanning robot reads parked",
     i2_applies, i2_holds},
    {"I3", "the scanning robot moves out of its safe zone only while the cutting robot reads parked", i3_applies,
     i3_holds},
    {"I4", "a clamp opens only while the cutting robot reads parked", i4_applies, i4_holds},
    {"I5", "the two solenoids of one valve are never energised together", i5_applies, never},
    {"I6", "heartbeat lost from a robot, or the valve terminal unreachable: no motion, no cutter", i6_applies,
     i6_holds},
    {"I7", "while clamped: clamp pressure, supply pressure and clamp switches must be right", i7_applies, i7_holds},
    {"I8", "after an abort, or a restart with a carcass in the cell, a new scan is required before any cut", i8_applies,
     i8_holds},
    {"I9", "the cutter runs only from a cut's approach to its retract, with I2's conditions true", i9_applies,
     i9_holds},
    {"C1", "calibration: no carcass present, cutter off, and the two robots never move at the same time", c1_applies,
     c1_holds},
};
constexpr int kTableSize = static_cast<int>(sizeof(kTable) / sizeof(kTable[0]));

}  // namespace

const InterlockRule* interlock_table(int* count) {
  if (count != nullptr) *count = kTableSize;
  return kTable;
}

const InterlockRule* check(const Request& r, const InterlockInputs& in) {
  for (const auto& rule : kTable) {
    if (rule.applies(r, in) && !rule.holds(r, in)) return &rule;
  }
  return nullptr;
}

const InterlockRule* must_stop(const InterlockInputs& in) {
  if (!in.terminal_ok || !in.scan_link_ok || !in.cut_link_ok) return &kTable[5];                           // I6
  if (in.clamped && (!in.clamp_pressure_ok || !in.supply_ok || !in.clamp_switches_ok)) return &kTable[6];  // I7
  return nullptr;
}

}  // namespace ovicut::app
