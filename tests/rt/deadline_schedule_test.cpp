// DeadlineSchedule and run_schedule against a fake clock: deadlines stay absolute, late wake-ups
// and skipped periods are counted exactly, and no catch-up burst follows an overrun. No real time
// is involved, so nothing here depends on machine load.
#include "rt/deadline_schedule.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace capstep::rt {
namespace {

TEST(RtDeadlineSchedule, DeadlinesAreAbsoluteAndLatencyDoesNotDrift) {
  DeadlineSchedule s(1000, 100);
  s.start(5000);
  EXPECT_EQ(s.deadline_ns(), 6000);
  // Wake 50 ns late every time, body 200 ns: deadlines must stay on the 1000 ns grid.
  for (int k = 0; k < 100; ++k) {
    const std::int64_t d = 6000 + 1000 * k;
    ASSERT_EQ(s.deadline_ns(), d);
    const WakeResult w = s.on_wake(d + 50);
    EXPECT_EQ(w.cycle, static_cast<std::uint64_t>(k));
    EXPECT_EQ(w.latency_ns, 50);
    EXPECT_FALSE(w.late);
    EXPECT_EQ(s.on_cycle_end(d + 250), 0U);
  }
  EXPECT_EQ(s.counters().cycles, 100U);
  EXPECT_EQ(s.counters().late_wakeups, 0U);
  EXPECT_EQ(s.counters().skipped_periods, 0U);
  EXPECT_EQ(s.counters().max_latency_ns, 50);
}

TEST(RtDeadlineSchedule, LateWakeupIsCountedAboveThresholdOnly) {
  DeadlineSchedule s(1000, 100);
  s.start(0);
  EXPECT_FALSE(s.on_wake(1100).late);  // exactly at the threshold: not late
  s.on_cycle_end(1150);
  EXPECT_TRUE(s.on_wake(2101).late);
  s.on_cycle_end(2150);
  EXPECT_EQ(s.counters().late_wakeups, 1U);
  EXPECT_EQ(s.counters().max_latency_ns, 101);
}

TEST(RtDeadlineSchedule, OverrunSkipsEveryPassedDeadlineAndCountsThem) {
  DeadlineSchedule s(1000, 100);
  s.start(0);  // d0 = 1000
  s.on_wake(1000);
  // Cycle ends at 4500: deadlines 2000, 3000, 4000 have passed -> 3 skipped, next = 5000.
  EXPECT_EQ(s.on_cycle_end(4500), 3U);
  EXPECT_EQ(s.deadline_ns(), 5000);
  // Ending exactly on the next deadline is not an overrun.
  s.on_wake(5000);
  EXPECT_EQ(s.on_cycle_end(6000), 0U);
  EXPECT_EQ(s.deadline_ns(), 6000);
  // Ending 1 ns after it is.
  s.on_wake(6000);
  EXPECT_EQ(s.on_cycle_end(7001), 1U);
  EXPECT_EQ(s.deadline_ns(), 8000);
  EXPECT_EQ(s.counters().overrun_cycles, 2U);
  EXPECT_EQ(s.counters().skipped_periods, 4U);
}

TEST(RtDeadlineSchedule, HugeStallIsAccountedInConstantTime) {
  DeadlineSchedule s(1000, 0);
  s.start(0);
  s.on_wake(1000);
  // An hour-long stall ending exactly on a deadline: every deadline before it is skipped.
  EXPECT_EQ(s.on_cycle_end(1000 + 3'600'000'000'000LL), 3'599'999'999ULL);
  EXPECT_EQ(s.deadline_ns(), 1000 + 3'600'000'000'000LL);
}

// Fake clock: sleeping advances time to the deadline plus a scripted wake-up latency; the body
// advances it by a scripted compute time.
struct FakeClock {
  std::int64_t t = 0;
  std::vector<std::int64_t> wake_latency;
  std::size_t sleeps = 0;
  std::vector<std::int64_t> slept_until;
  std::int64_t now() const { return t; }
  void sleep_until(std::int64_t deadline) {
    slept_until.push_back(deadline);
    if (t < deadline) t = deadline;
    t += sleeps < wake_latency.size() ? wake_latency[sleeps] : 0;
    ++sleeps;
  }
};

TEST(RtDeadlineSchedule, RunScheduleWithFakeClockCountsOverrunsAndNeverBursts) {
  FakeClock clock;
  clock.t = 10'000;
  clock.wake_latency = {5, 5, 700, 5, 5, 5};
  // Cycle 3 (index 3) computes for 2600 ns: it ends past two deadlines.
  const std::vector<std::int64_t> compute = {100, 100, 100, 2600, 100, 100};
  DeadlineSchedule s(1000, 500);
  std::vector<std::int64_t> latencies;
  run_schedule(
      s, clock,
      [&](const CycleInfo& info, const WakeResult&) { latencies.push_back(info.latency_ns); },
      [&](const CycleInfo& info) { clock.t += compute[info.cycle]; }, [] { return true; }, 6);
  EXPECT_EQ(latencies, (std::vector<std::int64_t>{5, 5, 700, 5, 5, 5}));
  // Deadlines: 11000, 12000, 13000, 14000, then cycle 3 ends at 14000+5+2600 = 16605:
  // 15000 and 16000 skipped, next 17000, 18000.
  EXPECT_EQ(clock.slept_until,
            (std::vector<std::int64_t>{11000, 12000, 13000, 14000, 17000, 18000}));
  EXPECT_EQ(s.counters().cycles, 6U);
  EXPECT_EQ(s.counters().late_wakeups, 1U);
  EXPECT_EQ(s.counters().overrun_cycles, 1U);
  EXPECT_EQ(s.counters().skipped_periods, 2U);
  EXPECT_EQ(s.counters().max_latency_ns, 700);
}

TEST(RtDeadlineSchedule, RunScheduleStopsWhenAsked) {
  FakeClock clock;
  DeadlineSchedule s(1000, 0);
  int cycles = 0;
  run_schedule(
      s, clock, [](const CycleInfo&, const WakeResult&) {}, [&](const CycleInfo&) { ++cycles; },
      [&] { return cycles < 3; }, 0);
  EXPECT_EQ(cycles, 3);
}

}  // namespace
}  // namespace capstep::rt
