#include "app/simulation/interlock_monitor.hpp"

#include <cstdio>

#include "sim/robot/robot_simulator.hpp"
#include "sim/valve_terminal/valve_terminal_model.hpp"

namespace ovicut::simulation {

void InterlockMonitor::breach(hal::Nanos now, const char* rule, const char* what) {
  ++count_;
  if (messages_.size() < 32) {
    char line[160];
    std::snprintf(line, sizeof line, "t=%.3fs %s: %s", hal::ns_to_s(now), rule, what);
    messages_.emplace_back(line);
  }
}

void InterlockMonitor::step(hal::Nanos now, const PlantView& v) {
  const auto& vt = *v.vt;
  const auto& m = vt.map();
  const bool estop_ok = vt.discrete_inputs[m.estop_ok] != 0;
  const bool guard_ok = vt.discrete_inputs[m.guard_ok] != 0;
  const bool close1 = vt.coil(m.clamp1_close), open1 = vt.coil(m.clamp1_open);
  const bool close2 = vt.coil(m.clamp2_close), open2 = vt.coil(m.clamp2_open);
  const bool cutter = vt.coil(m.cutter_on);
  const bool closed = vt.position(0) >= 0.999 && vt.position(1) >= 0.999;
  const bool pressure = vt.pressure(0) >= v.min_clamp_kpa && vt.pressure(1) >= v.min_clamp_kpa;
  const bool supply = vt.supply() >= v.min_supply_kpa;
  const bool scan_safe = v.scan->in_safe_zone(), cut_safe = v.cut->in_safe_zone();
  const bool scan_moving = v.scan->moving(), cut_moving = v.cut->moving();
  if (!last_.init) {
    last_ = Last{true, scan_safe, cut_safe, scan_moving, cut_moving, cutter, open1, open2, estop_ok, guard_ok, now};
    return;
  }
  if (estop_ok != last_.estop_ok || guard_ok != last_.guard_ok) last_.safety_changed = now;
  const bool safety_settled = now - last_.safety_changed > latency_;

  // I5
  if ((close1 && open1) || (close2 && open2)) breach(now, "I5", "both solenoids of one valve on");
  // I1: a robot starts moving while the safety chain is not healthy.
  const bool scan_starts = scan_moving && !last_.scan_moving;
  const bool cut_starts = cut_moving && !last_.cut_moving;
  if ((scan_starts || cut_starts) && !(estop_ok && guard_ok) && safety_settled) {
    breach(now, "I1", "robot motion started with the E-stop chain or the guard not healthy");
  }
  if (!v.calibration) {
    // I2: the cutting robot leaves its safe zone.
    if (last_.cut_safe && !cut_safe && !(closed && pressure && supply && scan_safe && !scan_moving)) {
      breach(now, "I2",
             "cutting robot left its safe zone without both clamps closed at pressure and the scanner parked");
    }
    // I3
    if (last_.scan_safe && !scan_safe && !(cut_safe && !cut_moving)) {
      breach(now, "I3", "scanning robot left its safe zone with the cutting robot not parked");
    }
    // I9: the cutter switched on outside its conditions.
    if (cutter && !last_.cutter && !(closed && pressure && scan_safe && !cut_safe)) {
      breach(now, "I9", "cutter switched on without clamps closed, scanner parked and the cutting robot at a cut");
    }
    if (cutter && cut_safe && !cut_moving) breach(now, "I9", "cutter running with the cutting robot parked");
  } else {
    if (scan_moving && cut_moving) breach(now, "C1", "both robots moving in calibration");
    if (cutter) breach(now, "C1", "cutter on in calibration");
  }
  // I4: an open pulse starts while the cutting robot is out of its safe zone.
  if (((open1 && !last_.open1) || (open2 && !last_.open2)) && !cut_safe) {
    breach(now, "I4", "clamp opened with the cutting robot out of its safe zone");
  }
  last_ = Last{true,  scan_safe, cut_safe, scan_moving, cut_moving,          cutter,
               open1, open2,     estop_ok, guard_ok,    last_.safety_changed};
}

}  // namespace ovicut::simulation
