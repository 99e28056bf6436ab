// LatencyProbe: slices merge with global cycle numbers, every cycle is recorded, and the measured
// loop body allocates nothing on its thread.
#include "rt/latency_probe.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "rt/clock.hpp"

namespace capstep::rt {
namespace {

LatencyProbeOptions quiet_options() {
  LatencyProbeOptions o;
  o.period_ns = 100'000;
  o.realtime = RealtimeOptions{};  // no mlockall in a test process (sanitizer shadow memory)
  o.realtime.prefault_stack_bytes = 64 * 1024;
  o.print_warnings = false;
  o.histogram_range_us = 2000;
  return o;
}

TEST(RtLatencyProbe, LoopBodyAllocatesNothing) {
  LatencyProbe probe(quiet_options());
  ASSERT_TRUE(probe.run_slice(300));
  EXPECT_EQ(probe.totals().cycles, 300U);
  EXPECT_EQ(probe.totals().loop_allocations, 0U);
  EXPECT_EQ(probe.histogram().count(), 300U);
}

TEST(RtLatencyProbe, SlicesMergeAndCountGlobally) {
  LatencyProbe probe(quiet_options());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(probe.run_slice(40));
  EXPECT_EQ(probe.totals().slices, 3U);
  EXPECT_EQ(probe.totals().cycles, 120U);
  EXPECT_EQ(probe.histogram().count(), 120U);
  for (const LatencyOutlier& o : probe.histogram().outliers()) EXPECT_LT(o.cycle, 120U);
  const LatencySummary s = probe.histogram().summary();
  EXPECT_LE(s.min_us, s.p50_us + 1.0);
  EXPECT_LE(s.p50_us, s.p99_us);
  EXPECT_LE(s.p99_us, s.max_us + 1.0);
}

// Spins for a known time per cycle, so its compute histogram can be checked against it.
class SpinWorkload final : public LatencyWorkload {
 public:
  explicit SpinWorkload(std::int64_t spin_ns) : spin_ns_(spin_ns) {}
  void run_cycle(std::uint64_t cycle) noexcept override {
    const std::int64_t end = monotonic_now_ns() + spin_ns_;
    while (monotonic_now_ns() < end) {
    }
    last_cycle = cycle;
    ++calls;
  }
  std::uint64_t calls = 0;
  std::uint64_t last_cycle = 0;

 private:
  std::int64_t spin_ns_;
};

TEST(RtLatencyProbe, TimesTheWorkloadEveryCycleAcrossSlices) {
  LatencyProbe probe(quiet_options());
  SpinWorkload work(20'000);
  ASSERT_TRUE(probe.run_slice(30));  // without a workload: no compute samples
  EXPECT_EQ(probe.compute_histogram().count(), 0U);
  probe.set_workload(&work);
  ASSERT_TRUE(probe.run_slice(50));
  ASSERT_TRUE(probe.run_slice(50));
  EXPECT_EQ(work.calls, 100U);
  EXPECT_EQ(work.last_cycle, 129U);  // global cycle numbers
  EXPECT_EQ(probe.compute_histogram().count(), 100U);
  EXPECT_EQ(probe.totals().loop_allocations, 0U);
  // Every cycle spun at least 20 us; a preempted one may take longer, never shorter.
  EXPECT_GE(probe.compute_histogram().min_ns(), 20'000);
}

TEST(RtLatencyProbe, RejectsZeroPeriod) {
  LatencyProbeOptions o = quiet_options();
  o.period_ns = 0;
  EXPECT_THROW(LatencyProbe{o}, std::invalid_argument);
}

}  // namespace
}  // namespace capstep::rt
