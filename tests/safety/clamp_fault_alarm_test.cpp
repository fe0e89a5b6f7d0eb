// The one clamp-fault-to-alarm mapping (app/safety/clamp_fault_alarm.hpp):
// the codes of interfaces.md and the rule of cell.md each fault enforces.
#include "app/safety/clamp_fault_alarm.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ovicut::app {
namespace {

using drivers::ClampFault;

TEST(ClampFaultAlarm, EveryFaultHasItsCodeAndRule) {
  struct Row {
    ClampFault fault;
    const char* code;
    const char* rule;
  };
  const Row rows[] = {
      {ClampFault::StrokeTimeout, "CLAMP_TIMEOUT", "I7"},
      {ClampFault::SensorDisagree, "CLAMP_SENSOR_DISAGREE", "I7"},
      {ClampFault::PressureLow, "PRESSURE_LOW", "I7"},
      {ClampFault::SupplyLow, "SUPPLY_LOW", "I7"},
      {ClampFault::TerminalLost, "VALVE_TERMINAL_LOST", "I6"},
  };
  for (const auto& r : rows) {
    const auto a = alarm_for(r.fault);
    ASSERT_TRUE(a.has_value()) << drivers::to_string(r.fault);
    EXPECT_STREQ(to_string(a->code), r.code);
    EXPECT_STREQ(a->rule, r.rule);
  }
  EXPECT_FALSE(alarm_for(ClampFault::None).has_value());
}

}  // namespace
}  // namespace ovicut::app
