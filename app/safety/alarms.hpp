#pragma once
// Alarms: stable codes (spec interfaces.md), each with its reaction and one
// line of operator text that says what happened and what to do. The active
// list has a fixed capacity; raising an alarm never allocates.
#include <array>
#include <cstdint>

#include "hal/clock.hpp"

namespace ovicut::app {

enum class AlarmCode : std::uint8_t {
  ClampTimeout,
  ClampSensorDisagree,
  PressureLow,
  SupplyLow,
  RobotHeartbeatLost,
  RobotFault,
  ValveTerminalLost,
  CutterFault,
  Estop,
  GuardOpen,
  PlanRejected,
  CalibrationInvalid,
  ScanFailed,
  RobotCommandFailed,
  PathRejected,
  InterlockRefused,
  CarcassStateUnknown,
  CarcassLost,
  CalibrationFailed,
};
inline constexpr int kAlarmCodeCount = 19;

// What the cell does when the alarm is raised. Every reaction but Warn stops
// both robots and switches the cutter off first (I6, I7, I9).
enum class Reaction : std::uint8_t {
  Warn,   // recorded; no state change
  Hold,   // recoverable: Holding -> Held, an operator clears the cause and Unholds or Stops
  Stop,   // the cell stops (Stopping -> Stopped)
  Abort,  // E-stop: Aborting -> Aborted; Clear, then a new scan before any cut (I8)
};

struct AlarmInfo {
  const char* code;  // stable, e.g. "PRESSURE_LOW"
  Reaction reaction;
  const char* operator_text;
};

const AlarmInfo& alarm_info(AlarmCode c);
inline const char* to_string(AlarmCode c) { return alarm_info(c).code; }
const char* to_string(Reaction r);

struct Alarm {
  AlarmCode code{};
  hal::Nanos time = 0;  // monotonic, when raised
  std::uint32_t carcass_id = 0;
  std::int32_t detail = 0;  // which clamp (1, 2) or robot (1 scanning, 2 cutting), or a fault code
};

// The alarms that are active now (raised and not yet cleared). Raising an
// active code again changes nothing (the list keeps the first occurrence):
// raised_total counts occurrences, not how often a held condition is seen.
class AlarmList {
 public:
  static constexpr std::size_t kCapacity = 16;
  // True when newly raised (not active before).
  bool raise(AlarmCode c, hal::Nanos now, std::uint32_t carcass, std::int32_t detail = 0);
  [[nodiscard]] bool active(AlarmCode c) const;
  void clear_all() { n_ = 0; }
  void clear(AlarmCode c);
  [[nodiscard]] std::size_t size() const { return n_; }
  [[nodiscard]] const Alarm& operator[](std::size_t i) const { return a_[i]; }
  [[nodiscard]] std::uint64_t raised_total() const { return total_; }
  // The strongest reaction among the active alarms.
  [[nodiscard]] Reaction strongest() const;

 private:
  std::array<Alarm, kCapacity> a_{};
  std::size_t n_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace ovicut::app
