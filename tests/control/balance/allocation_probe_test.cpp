// The allocation counter must see allocations made from this binary, or every "0 allocations"
// test here would pass vacuously.
#include "tests/control/balance/allocation_probe.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

TEST(AllocationProbe, CountsHeapAllocationsInControlTests) {
  ASSERT_TRUE(capstep::rt::allocation_counting_active());
  capstep::test::AllocationScope scope;
  std::vector<int> v(100, 3);
  EXPECT_GE(scope.allocations(), 1u);
  EXPECT_EQ(v[99], 3);
}

}  // namespace
