// Greedy set multicover: the fewest sets on small cases with a known
// answer, demands of two views, the shortfall no set can meet, and the
// reverse delete.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/scan_design/set_cover.hpp"

namespace ovicut::sim {
namespace {

TEST(SetCover, TakesTheBiggestFirstAndStopsWhenAllAreCovered) {
  // {0..5} covered by {0,1,2} + {3,4,5}; the small sets are not needed.
  const std::vector<std::vector<std::size_t>> sets{{0, 1}, {0, 1, 2}, {3, 4, 5}, {2, 3}, {5}};
  const auto r = greedy_multicover(sets, std::vector<int>(6, 1));
  ASSERT_EQ(r.chosen.size(), 2u);
  EXPECT_EQ(r.chosen[0], 1u);  // ties go to the lower index
  EXPECT_EQ(r.chosen[1], 2u);
  EXPECT_EQ(r.shortfall, 0u);
  EXPECT_EQ(r.unmet_elements, 0u);
  EXPECT_TRUE(std::all_of(r.left.begin(), r.left.end(), [](int n) { return n == 0; }));
}

TEST(SetCover, TwoViewsNeedTwoDistinctSets) {
  const std::vector<std::vector<std::size_t>> sets{{0, 1}, {0}, {1}, {0, 1}};
  const auto r = greedy_multicover(sets, {2, 2});
  ASSERT_EQ(r.chosen.size(), 2u);
  EXPECT_EQ(r.chosen[0], 0u);
  EXPECT_EQ(r.chosen[1], 3u);
}

TEST(SetCover, ReportsWhatNoSetCanCover) {
  const std::vector<std::vector<std::size_t>> sets{{0}, {1}};
  const auto r = greedy_multicover(sets, {1, 2, 1});  // element 1 has one set, element 2 none
  EXPECT_EQ(r.chosen.size(), 2u);
  EXPECT_EQ(r.shortfall, 2u);
  EXPECT_EQ(r.unmet_elements, 2u);
  EXPECT_EQ(r.left[1], 1);
  EXPECT_EQ(r.left[2], 1);
}

TEST(SetCover, ReverseDeleteDropsASetTheLaterOnesMakeRedundant) {
  const std::vector<std::vector<std::size_t>> sets2{{0, 1, 2, 3}, {0, 1, 4}, {2, 3, 5}};
  const auto r = greedy_multicover(sets2, std::vector<int>(6, 1));
  // greedy takes 0 (4 new), then 1 (1 new: 4), then 2 (1 new: 5); 0 is then redundant
  EXPECT_EQ(r.pruned, 1u);
  ASSERT_EQ(r.chosen.size(), 2u);
  EXPECT_EQ(r.chosen[0], 1u);
  EXPECT_EQ(r.chosen[1], 2u);
  EXPECT_EQ(r.shortfall, 0u);
}

}  // namespace
}  // namespace ovicut::sim
