#pragma once
// The one mapping from a clamp's fault (drivers/clamp_bank) to the cell's
// alarm and the interlock rule it enforces (spec cell.md, interfaces.md).
#include <optional>

#include "app/safety/alarms.hpp"
#include "drivers/clamp_bank/clamp_bank.hpp"

namespace ovicut::app {

struct FaultAlarm {
  AlarmCode code;
  const char* rule;  // interlock id, e.g. "I7"
};

// nullopt for ClampFault::None.
std::optional<FaultAlarm> alarm_for(drivers::ClampFault f);

}  // namespace ovicut::app
