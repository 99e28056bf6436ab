// StageTimings: laps land in the right stage's histogram without allocating.
#include "rt/stage_timing.hpp"

#include <gtest/gtest.h>

#include "rt/allocation_counter.hpp"

namespace capstep::rt {
namespace {

TEST(RtStageTiming, LapsRecordPerStageWithoutAllocation) {
  StageTimings timings({"read", "update", "write"}, 100, 4);
  ASSERT_EQ(timings.size(), 3U);
  EXPECT_EQ(timings.name(1), "update");
  AllocationScope scope;
  for (std::uint64_t cycle = 0; cycle < 100; ++cycle) {
    StageTimer t(timings, cycle, monotonic_now_ns());
    t.lap(0);
    const std::int64_t spin_until = monotonic_now_ns() + 20'000;
    while (monotonic_now_ns() < spin_until) {
    }
    t.lap(1);
    t.lap(2);
  }
  EXPECT_EQ(scope.allocations(), 0U);
  for (std::size_t s = 0; s < 3; ++s) EXPECT_EQ(timings.histogram(s).count(), 100U);
  EXPECT_GE(timings.histogram(1).min_ns(), 20'000);  // spun at least 20 us
}

}  // namespace
}  // namespace capstep::rt
