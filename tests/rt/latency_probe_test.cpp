// LatencyProbe: slices merge with global cycle numbers, every cycle is recorded, and the measured
// loop body allocates nothing on its thread.
#include "rt/latency_probe.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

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

TEST(RtLatencyProbe, RejectsZeroPeriod) {
  LatencyProbeOptions o = quiet_options();
  o.period_ns = 0;
  EXPECT_THROW(LatencyProbe{o}, std::invalid_argument);
}

}  // namespace
}  // namespace capstep::rt
