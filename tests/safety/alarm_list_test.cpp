// The active alarm list (app/safety/alarms.hpp): a condition seen again
// while its alarm is active is the same occurrence, so the status's
// alarms_raised counts occurrences, not control cycles.
#include <gtest/gtest.h>

#include "app/safety/alarms.hpp"

namespace ovicut::app {
namespace {

TEST(AlarmList, AHeldConditionIsOneOccurrence) {
  AlarmList a;
  EXPECT_TRUE(a.raise(AlarmCode::PressureLow, 10, 1));
  for (int cycle = 0; cycle < 1000; ++cycle) EXPECT_FALSE(a.raise(AlarmCode::PressureLow, 20 + cycle, 1));
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].time, 10);  // the first occurrence is kept
  EXPECT_EQ(a.raised_total(), 1u);
  EXPECT_TRUE(a.raise(AlarmCode::SupplyLow, 30, 1));
  EXPECT_EQ(a.raised_total(), 2u);
  // cleared and raised again: a new occurrence
  a.clear(AlarmCode::PressureLow);
  EXPECT_TRUE(a.raise(AlarmCode::PressureLow, 40, 2));
  EXPECT_EQ(a.raised_total(), 3u);
  EXPECT_EQ(a.size(), 2u);
}

}  // namespace
}  // namespace ovicut::app
