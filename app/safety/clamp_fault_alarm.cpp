#include "app/safety/clamp_fault_alarm.hpp"

namespace ovicut::app {

std::optional<FaultAlarm> alarm_for(drivers::ClampFault f) {
  switch (f) {
    case drivers::ClampFault::StrokeTimeout:
      return FaultAlarm{AlarmCode::ClampTimeout, "I7"};
    case drivers::ClampFault::SensorDisagree:
      return FaultAlarm{AlarmCode::ClampSensorDisagree, "I7"};
    case drivers::ClampFault::PressureLow:
      return FaultAlarm{AlarmCode::PressureLow, "I7"};
    case drivers::ClampFault::SupplyLow:
      return FaultAlarm{AlarmCode::SupplyLow, "I7"};
    case drivers::ClampFault::TerminalLost:
      return FaultAlarm{AlarmCode::ValveTerminalLost, "I6"};
    case drivers::ClampFault::None:
      break;
  }
  return std::nullopt;
}

}  // namespace ovicut::app
