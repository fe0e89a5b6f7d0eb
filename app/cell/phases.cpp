#include "app/cell/phases.hpp"

namespace ovicut::app {

const char* to_string(Phase p) {
  static constexpr const char* kNames[kPhaseCount] = {
      "none",          "wait_carcass", "identify",  "clamp",       "scan_move",   "scan_settle",
      "scan_acquire",  "scan_park",    "plan",      "cut_transit", "cut_spin_up", "cut_run",
      "cut_spin_down", "cutter_park",  "sterilise", "unclamp",     "release",     "recover"};
  return kNames[static_cast<int>(p)];
}

const char* cycle_step(Phase p) {
  switch (p) {
    case Phase::None:
      return "idle";
    case Phase::WaitCarcass:
      return "wait";
    case Phase::Identify:
      return "carcass_id";
    case Phase::Clamp:
      return "clamp";
    case Phase::ScanMove:
    case Phase::ScanSettle:
    case Phase::ScanAcquire:
    case Phase::ScanPark:
      return "scan";
    case Phase::Plan:
      return "plan";
    case Phase::CutTransit:
    case Phase::CutSpinUp:
    case Phase::CutRun:
    case Phase::CutSpinDown:
      return "cut";
    case Phase::CutterPark:
      return "park";
    case Phase::Sterilise:
      return "sterilise";
    case Phase::Unclamp:
      return "unclamp";
    case Phase::Release:
      return "release";
    case Phase::Recover:
      return "recover";
  }
  return "?";
}

}  // namespace ovicut::app
