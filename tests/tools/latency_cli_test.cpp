// `capstep latency` end to end: bad input gives a clear error and a non-zero exit; a short run
// writes the CSV, the plot script and a JSON summary with the documented keys; --vs-cyclictest
// adds the cyclictest row and the ratios.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "tests/tools/cli.hpp"

namespace {

using capstep::test::CliResult;
using capstep::test::read_text;
using capstep::test::run_capstep;

std::string temp_dir(const std::string& name) {
  return std::string(CAPSTEP_BINARY_DIR) + "/test-out/" + name + "-" + std::to_string(getpid());
}

void expect_error(const std::string& args, const std::string& needle) {
  const CliResult r = run_capstep("latency " + args);
  EXPECT_NE(r.status, 0) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  EXPECT_EQ(r.output.find("samples"), std::string::npos) << "measured despite bad input: " << args;
}

TEST(ToolsLatencyCli, ZeroPeriodIsRejected) {
  expect_error("--period 0", "--period must be in [10us, 1s]");
}

TEST(ToolsLatencyCli, MalformedPeriodIsRejected) { expect_error("--period 1xs", "e.g. 1ms"); }

TEST(ToolsLatencyCli, PriorityOutOfRangeIsRejected) {
  expect_error("--priority 150 --duration 1s", "SCHED_FIFO priorities are 1..99");
  expect_error("--priority -4 --duration 1s", "out of range");
}

TEST(ToolsLatencyCli, NonexistentCpuIsRejected) {
  expect_error("--cpu 4000 --duration 1s", "cpu 4000 does not exist");
}

TEST(ToolsLatencyCli, UnknownLoadIsRejected) { expect_error("--load disk", "unknown load 'disk'"); }

TEST(ToolsLatencyCli, ShortRunWritesCsvPlotAndJson) {
  const std::string dir = temp_dir("latency");
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const CliResult r = run_capstep("latency --period 500us --duration 0.3s --no-mlock --out " + dir +
                                  " --json " + dir + "/summary.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("p99.9_us"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 heap allocations in the loop"), std::string::npos) << r.output;
  const std::string csv = read_text(dir + "/latency_histogram.csv");
  EXPECT_EQ(csv.rfind("latency_us,capstep_count,capstep_fraction_at_or_above\n0,", 0), 0U)
      << csv.substr(0, 80);
  EXPECT_NE(read_text(dir + "/latency_histogram.png.gp").find("pngcairo"), std::string::npos);
  EXPECT_NE(read_text(dir + "/latency_tail.png.gp").find("logscale y"), std::string::npos);
  const std::string json = read_text(dir + "/summary.json");
  for (const char* key :
       {"\"capstep\"", "\"samples\": 600", "\"min_us\"", "\"mean_us\"", "\"p50_us\"", "\"p99_us\"",
        "\"p99_9_us\"", "\"max_us\"", "\"overruns\"", "\"loop_allocations\": 0"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  EXPECT_EQ(json.find("\"cyclictest\""), std::string::npos);
}

TEST(ToolsLatencyCli, UnknownWorkloadIsRejected) {
  expect_error("--workload physics", "--workload must be none or cycle");
}

// The control cycle as the loop body: its compute time is reported, in the table and the JSON,
// and the loop still allocates nothing (the frames were recorded before it started).
TEST(ToolsLatencyCli, CycleWorkloadReportsItsComputeTime) {
  const std::string dir = temp_dir("latency-cycle");
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const CliResult r =
      run_capstep("latency --workload cycle --period 1ms --duration 0.5s --no-mlock --out " + dir +
                  " --json " + dir + "/summary.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("cycle compute (us)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("over 500 cycles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 heap allocations in the loop"), std::string::npos) << r.output;
  const std::string json = read_text(dir + "/summary.json");
  EXPECT_NE(json.find("\"stages\": {\"cycle\": {\"count\": 500"), std::string::npos) << json;
  EXPECT_NE(json.find("\"p99_9_us\""), std::string::npos) << json;
}

TEST(ToolsLatencyCli, VsCyclictestReportsBothRowsAndRatios) {
  if (access("/usr/bin/cyclictest", X_OK) != 0) GTEST_SKIP() << "cyclictest not installed";
  const std::string dir = temp_dir("latency-vs");
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const CliResult r = run_capstep(
      "latency --period 1ms --duration 0.2s --slices 2 --no-mlock "
      "--vs-cyclictest --out " +
      dir + " --json " + dir + "/vs.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("cyclictest"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ratio"), std::string::npos) << r.output;
  const std::string json = read_text(dir + "/vs.json");
  for (const char* key : {"\"capstep\"", "\"cyclictest\"", "\"ratio\"", "\"p99\"", "\"p99_9\"",
                          "\"max\"", "\"samples\": 200"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  EXPECT_EQ(read_text(dir + "/latency_histogram.csv")
                .rfind("latency_us,capstep_count,cyclictest_count,capstep_fraction_at_or_above,"
                       "cyclictest_fraction_at_or_above\n",
                       0),
            0U);
}

}  // namespace
