#include "app/safety/alarms.hpp"

namespace ovicut::app {
namespace {
constexpr AlarmInfo kInfo[kAlarmCodeCount] = {
    {"CLAMP_TIMEOUT", Reaction::Hold,
     "a clamp did not reach its limit switch in time: check air, valve and switch, then Unhold or Stop"},
    {"CLAMP_SENSOR_DISAGREE", Reaction::Hold,
     "a clamp's limit switches disagree (both on, or changed with no command): check the switches and the clamp"},
    {"PRESSURE_LOW", Reaction::Hold,
     "clamp pressure below its minimum: check the clamp's air line and seals before releasing the hold"},
    {"SUPPLY_LOW", Reaction::Hold, "supply pressure below its minimum: restore the air supply, then Unhold or Stop"},
    {"ROBOT_HEARTBEAT_LOST", Reaction::Hold,
     "a robot stopped answering: check its controller and the link; the cut will not resume by itself"},
    {"ROBOT_FAULT", Reaction::Hold,
     "a robot controller reports a fault: read it on the teach pendant, clear it there, then Unhold or Stop"},
    {"VALVE_TERMINAL_LOST", Reaction::Hold,
     "the valve terminal does not answer: safety state unknown, robots stopped; check its power and network"},
    {"CUTTER_FAULT", Reaction::Hold,
     "the cutter's running signal does not follow its command: check the cutter motor and its feedback"},
    {"ESTOP", Reaction::Abort,
     "E-stop chain open: make the cell safe, release the E-stop, then Clear and Reset; the carcass must be scanned "
     "again"},
    {"GUARD_OPEN", Reaction::Hold,
     "guard open or light curtain broken: clear the cell and close the guard, then Unhold or Stop"},
    {"PLAN_REJECTED", Reaction::Hold,
     "no safe cut plan for this carcass (see the journal): remove it for manual cutting, then Stop or Unhold"},
    {"CALIBRATION_INVALID", Reaction::Stop,
     "calibration missing, expired or out of limits: run the calibration mode before production"},
    {"SCAN_FAILED", Reaction::Hold,
     "the scanner delivered no cloud: check the scanner and its cable, then Unhold to scan again"},
    {"ROBOT_COMMAND_FAILED", Reaction::Hold,
     "a robot refused or did not acknowledge a command: check the robot's mode and program"},
    {"PATH_REJECTED", Reaction::Hold,
     "the cutting robot refused a cut path download: check the link, then Unhold to download again"},
    {"INTERLOCK_REFUSED", Reaction::Hold,
     "an output was refused by an interlock (see the journal for the rule); nothing unsafe was sent"},
    {"CARCASS_STATE_UNKNOWN", Reaction::Warn,
     "the cell restarted or aborted with a carcass in it: Clear, and it will be scanned again before any cut"},
    {"CARCASS_LOST", Reaction::Hold, "the carcass-present input went off during the cycle: check the hook"},
    {"CALIBRATION_FAILED", Reaction::Stop,
     "the calibration could not be solved (see the journal): check the target and the poses, then run it again"},
};
}  // namespace

const AlarmInfo& alarm_info(AlarmCode c) { return kInfo[static_cast<int>(c)]; }

const char* to_string(Reaction r) {
  switch (r) {
    case Reaction::Warn:
      return "warn";
    case Reaction::Hold:
      return "hold";
    case Reaction::Stop:
      return "stop";
    case Reaction::Abort:
      return "abort";
  }
  return "?";
}

bool AlarmList::raise(AlarmCode c, hal::Nanos now, std::uint32_t carcass, std::int32_t detail) {
  if (active(c)) return false;  // still the same occurrence: not counted again
  ++total_;
  if (n_ == kCapacity) return false;  // full: the first kCapacity alarms say enough
  a_[n_++] = Alarm{c, now, carcass, detail};
  return true;
}

bool AlarmList::active(AlarmCode c) const {
  for (std::size_t i = 0; i < n_; ++i) {
    if (a_[i].code == c) return true;
  }
  return false;
}

void AlarmList::clear(AlarmCode c) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (a_[i].code != c) a_[w++] = a_[i];
  }
  n_ = w;
}

Reaction AlarmList::strongest() const {
  Reaction r = Reaction::Warn;
  for (std::size_t i = 0; i < n_; ++i) {
    const Reaction x = alarm_info(a_[i].code).reaction;
    if (static_cast<int>(x) > static_cast<int>(r)) r = x;
  }
  return r;
}

}  // namespace ovicut::app
