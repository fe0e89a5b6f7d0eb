// No heap allocation inside either solver: a malloc-level counter around the
// calls, and Eigen's own runtime check (EIGEN_RUNTIME_NO_MALLOC) in this unit.
#include <gtest/gtest.h>

#include "algo/calib/paper.hpp"
#include "algo/calib/robust.hpp"
#include "alloc_counter.hpp"
#include "test_util.hpp"

namespace ovicut::calib {
namespace {

TEST(CalibAlloc, SolversDoNotAllocate) {
  if (!ovicut::test::AllocCounter::available())
    GTEST_SKIP() << "malloc-level allocation counter unavailable (sanitizer build): not checked here";
  auto set = test::make_set(77, 100, 0.05, 0.1, 0.1);
  auto big = test::make_set(78, kMaxSamples, 0.05, 0.1, 0.0);
  ASSERT_TRUE(set && big);
  auto result = std::make_unique<CalibOutcome>(unexpected(CalibError{}));
  PaperOptions po;
  po.init = PaperInit::ClosedForm;
  po.max_iterations = 200;
  std::size_t allocs = 0;
  {
    Eigen::internal::set_is_malloc_allowed(false);
    ovicut::test::AllocScope scope;
    *result = solve_robust(set->measured.span(), RobustOptions{});
    const bool ok1 = result->has_value();
    *result = solve_robust(big->measured.span(), RobustOptions{});
    const bool ok2 = result->has_value();
    *result = solve_paper(set->measured.span(), po);
    const bool ok3 = result->has_value();
    po.init = PaperInit::Identity;
    *result = solve_paper(set->measured.span(), po);
    allocs = scope.allocations();
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_TRUE(ok1 && ok2 && ok3);
  }
  EXPECT_EQ(allocs, 0u);
}

}  // namespace
}  // namespace ovicut::calib
