// TablePlan (drivers/valve_terminal/table_plan.hpp): runs of consecutive
// addresses, and no position for an address it does not hold.
#include "drivers/valve_terminal/table_plan.hpp"

#include <gtest/gtest.h>

namespace ovicut::drivers {
namespace {

TEST(TablePlan, FormsRunsAndFindsEveryAddedAddress) {
  TablePlan<5> p;
  for (int a : {12, 10, 11, 20, 21}) ASSERT_TRUE(p.add(static_cast<std::uint16_t>(a)));
  ASSERT_TRUE(p.build(true));
  ASSERT_EQ(p.run_count(), 2u);
  EXPECT_EQ(p.run(0).start, 10);
  EXPECT_EQ(p.run(0).count, 3);
  EXPECT_EQ(p.run(1).start, 20);
  EXPECT_EQ(p.run(1).offset, 3);
  EXPECT_EQ(p.find(11), 1u);
  EXPECT_EQ(p.find(21), 4u);
}

TEST(TablePlan, UnknownAddressHasNoPosition) {
  TablePlan<3> p;
  ASSERT_TRUE(p.add(0));
  ASSERT_TRUE(p.add(1));
  ASSERT_TRUE(p.build(false));
  EXPECT_FALSE(p.find(2).has_value());  // never position 0 by default
  EXPECT_FALSE(p.find(65535).has_value());
}

TEST(TablePlan, TooManyAddressesRefuseToBuild) {
  TablePlan<2> p;
  EXPECT_TRUE(p.add(1));
  EXPECT_TRUE(p.add(2));
  EXPECT_FALSE(p.add(3));
  EXPECT_FALSE(p.build(false));
}

TEST(TablePlan, SharedCoilAddressRefusedWhenUnique) {
  TablePlan<3> p;
  (void)p.add(4);
  (void)p.add(4);
  EXPECT_FALSE(p.build(true));
}

}  // namespace
}  // namespace ovicut::drivers
