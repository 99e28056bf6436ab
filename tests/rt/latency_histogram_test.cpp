// LatencyHistogram: bins, exact outliers with cycle indices, percentiles against a sorted
// reference, merge, and no allocation while recording.
#include "rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include "rt/allocation_counter.hpp"

namespace capstep::rt {
namespace {

// Reference percentile with the histogram's definition: value of rank ceil(p n), truncated to
// whole us when below the range.
double reference_percentile_us(std::vector<std::int64_t> v, double p, std::int64_t range_us) {
  std::sort(v.begin(), v.end());
  const auto rank =
      static_cast<std::size_t>(std::max(1.0, std::ceil(p * static_cast<double>(v.size()) - 1e-9)));
  const std::int64_t x = v[rank - 1];
  return x / 1000 < range_us ? static_cast<double>(x / 1000) : static_cast<double>(x) / 1000.0;
}

TEST(RtLatencyHistogram, BinsMinMeanMax) {
  LatencyHistogram h(100, 8);
  h.record(1500, 0);    // bin 1
  h.record(1999, 1);    // bin 1
  h.record(42'000, 2);  // bin 42
  h.record(-300, 3);    // bin 0, min stays exact
  EXPECT_EQ(h.count(), 4U);
  EXPECT_EQ(h.bin(0), 1U);
  EXPECT_EQ(h.bin(1), 2U);
  EXPECT_EQ(h.bin(42), 1U);
  EXPECT_EQ(h.min_ns(), -300);
  EXPECT_EQ(h.max_ns(), 42'000);
  EXPECT_DOUBLE_EQ(h.mean_ns(), (1500.0 + 1999.0 + 42000.0 - 300.0) / 4.0);
  EXPECT_EQ(h.overflows(), 0U);
}

TEST(RtLatencyHistogram, OverflowsKeptExactlyUpToCapacityThenCounted) {
  LatencyHistogram h(10, 2);
  h.record(5'000, 0);
  h.record(10'000, 7);  // first value at the range: overflow
  h.record(250'123, 9);
  h.record(99'999, 11);  // buffer full: counted as lost
  EXPECT_EQ(h.overflows(), 3U);
  EXPECT_EQ(h.outliers_lost(), 1U);
  const auto o = h.outliers();
  ASSERT_EQ(o.size(), 2U);
  EXPECT_EQ(o[0].value_ns, 10'000);
  EXPECT_EQ(o[0].cycle, 7U);
  EXPECT_EQ(o[1].value_ns, 250'123);
  EXPECT_EQ(o[1].cycle, 9U);
  EXPECT_EQ(h.max_ns(), 250'123);
}

TEST(RtLatencyHistogram, PercentilesMatchSortedReference) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(20'000.0), 0.6);
  LatencyHistogram h(200, 100'000);
  std::vector<std::int64_t> values;
  for (int i = 0; i < 50'000; ++i) {
    const auto v = static_cast<std::int64_t>(dist(rng));
    values.push_back(v);
    h.record(v, static_cast<std::uint64_t>(i));
  }
  ASSERT_GT(h.overflows(), 0U);  // the tail crosses the 200 us range: exact outliers used
  for (double p : {0.01, 0.5, 0.9, 0.99, 0.999, 0.9999, 1.0}) {
    bool saturated = true;
    EXPECT_DOUBLE_EQ(h.percentile_us(p, &saturated), reference_percentile_us(values, p, 200)) << p;
    EXPECT_FALSE(saturated);
  }
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 50'000U);
  EXPECT_DOUBLE_EQ(s.max_us,
                   static_cast<double>(*std::max_element(values.begin(), values.end())) / 1000.0);
  EXPECT_DOUBLE_EQ(s.p99_9_us, reference_percentile_us(values, 0.999, 200));
}

TEST(RtLatencyHistogram, PercentileOnLostOutlierIsFlaggedSaturated) {
  LatencyHistogram h(10, 0);
  for (int i = 0; i < 10; ++i) h.record(50'000, static_cast<std::uint64_t>(i));
  bool saturated = false;
  EXPECT_DOUBLE_EQ(h.percentile_us(0.5, &saturated), 10.0);
  EXPECT_TRUE(saturated);
  EXPECT_TRUE(h.summary().percentiles_saturated);
}

TEST(RtLatencyHistogram, MergeAddsEverything) {
  LatencyHistogram a(50, 4);
  LatencyHistogram b(50, 4);
  a.record(3'000, 0);
  a.record(60'000, 1);
  b.record(1'000, 0);
  b.record(3'500, 1);
  b.record(70'000, 2);
  a.merge(b);
  EXPECT_EQ(a.count(), 5U);
  EXPECT_EQ(a.bin(3), 2U);
  EXPECT_EQ(a.bin(1), 1U);
  EXPECT_EQ(a.overflows(), 2U);
  EXPECT_EQ(a.outliers().size(), 2U);
  EXPECT_EQ(a.min_ns(), 1'000);
  EXPECT_EQ(a.max_ns(), 70'000);
  EXPECT_EQ(a.sum_ns(), 3'000 + 60'000 + 1'000 + 3'500 + 70'000);
  LatencyHistogram wide(100, 0);
  wide.record(80'000, 0);  // bin 80: beyond a's range, folds into overflow of unknown value
  a.merge(wide);
  EXPECT_EQ(a.overflows(), 3U);
  EXPECT_EQ(a.outliers_lost(), 1U);
}

TEST(RtLatencyHistogram, ImportedBinsCountAndOverflow) {
  LatencyHistogram h(20, 0);
  h.add_bin_count(4, 10);
  h.add_bin_count(25, 2);  // beyond range
  h.set_exact_stats(3'000, 31'000, 10 * 4'000 + 2 * 25'000);
  EXPECT_EQ(h.count(), 12U);
  EXPECT_EQ(h.overflows(), 2U);
  EXPECT_EQ(h.count_at_or_above_us(4), 12U);
  EXPECT_EQ(h.count_at_or_above_us(5), 2U);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.5), 4.0);
  EXPECT_EQ(h.min_ns(), 3'000);
}

TEST(RtLatencyHistogram, RecordingAllocatesNothing) {
  LatencyHistogram h(1000, 16);
  AllocationScope scope;
  for (std::uint64_t i = 0; i < 100'000; ++i)
    h.record(static_cast<std::int64_t>(i * 37 % 2'000'000), i);
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_GT(h.overflows(),
            16U);  // the outlier buffer filled up and overflowed, still no allocation
}

TEST(RtLatencyHistogram, ConcurrentReaderSeesConsistentSnapshots) {
  LatencyHistogram h(100, 256);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 0; i < 200'000; ++i)
      h.record(static_cast<std::int64_t>((i % 150) * 1000), i);
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0;
  while (!done.load(std::memory_order_acquire)) {
    const std::uint64_t n = h.count();
    EXPECT_GE(n, last);
    last = n;
    for (const LatencyOutlier& o : h.outliers()) ASSERT_GE(o.value_ns, 100'000);
  }
  writer.join();
  EXPECT_EQ(h.count(), 200'000U);
}

}  // namespace
}  // namespace capstep::rt
