// cyclictest argv and output parsing (a recorded -q -h output of rt-tests 2.4 on Debian 12), and
// one real short run when cyclictest is installed.
#include "rt/cyclictest.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace capstep::rt {
namespace {

constexpr const char* kOutput =
    "# /dev/cpu_dma_latency set to 0us\n"
    "# Histogram\n"
    "000000 000000\n"
    "000001 000000\n"
    "000002 000004\n"
    "000003 000010\n"
    "000004 000005\n"
    "000005 000000\n"
    "# Total: 000000019\n"
    "# Min Latencies: 00002\n"
    "# Avg Latencies: 00003\n"
    "# Max Latencies: 00183\n"
    "# Histogram Overflows: 00001\n"
    "# Histogram Overflow at cycle number:\n"
    "# Thread 0: 00012\n";

TEST(RtCyclictest, ArgumentsMatchTheDocumentedMethod) {
  CyclictestOptions o;
  o.period_us = 500;
  o.priority = 80;
  o.cpu = 1;
  o.histogram_range_us = 2000;
  o.loops = 3000;
  const std::vector<std::string> expected = {"-m", "-q",   "-p", "80",   "-i", "500",
                                             "-h", "2000", "-l", "3000", "-a", "1"};
  EXPECT_EQ(cyclictest_arguments(o), expected);
  o.priority = 0;
  o.cpu = -1;
  EXPECT_EQ(cyclictest_arguments(o),
            (std::vector<std::string>{"-m", "-q", "-i", "500", "-h", "2000", "-l", "3000"}));
}

TEST(RtCyclictest, ParsesHistogramAndMergesSlices) {
  LatencyHistogram h(6, 0);
  const CyclictestRun run = parse_cyclictest_output(kOutput, h);
  EXPECT_EQ(run.samples, 20U);
  EXPECT_EQ(run.overflows, 1U);
  EXPECT_EQ(run.min_us, 2);
  EXPECT_EQ(run.avg_us, 3);
  EXPECT_EQ(run.max_us, 183);
  EXPECT_EQ(h.count(), 20U);
  EXPECT_EQ(h.bin(3), 10U);
  EXPECT_EQ(h.overflows(), 1U);
  EXPECT_EQ(h.min_ns(), 2000);
  EXPECT_EQ(h.max_ns(), 183'000);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.5), 3.0);
  parse_cyclictest_output(kOutput, h);  // a second slice
  EXPECT_EQ(h.count(), 40U);
  EXPECT_EQ(h.bin(2), 8U);
  EXPECT_DOUBLE_EQ(h.mean_ns(), 3000.0);
}

TEST(RtCyclictest, RejectsOutputWithoutSummary) {
  LatencyHistogram h(6, 0);
  EXPECT_THROW(parse_cyclictest_output("000001 000004\n", h), std::runtime_error);
  EXPECT_EQ(h.count(), 0U);
}

TEST(RtCyclictest, MissingExecutableIsAClearError) {
  CyclictestOptions o;
  o.executable = "cyclictest-that-does-not-exist";
  try {
    run_cyclictest(o);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rt-tests"), std::string::npos) << e.what();
  }
}

TEST(RtCyclictest, ShortRealRunParses) {
  if (access("/usr/bin/cyclictest", X_OK) != 0) GTEST_SKIP() << "cyclictest not installed";
  CyclictestOptions o;
  o.period_us = 200;
  o.loops = 50;
  o.lock_memory = false;
  o.histogram_range_us = 5000;
  LatencyHistogram h(5000, 0);
  const CyclictestRun run = parse_cyclictest_output(run_cyclictest(o), h);
  EXPECT_EQ(run.samples, 50U);
  EXPECT_EQ(h.count(), 50U);
}

}  // namespace
}  // namespace capstep::rt
