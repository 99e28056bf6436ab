#pragma once
/// Runs Debian's cyclictest (rt-tests) for a side-by-side measurement and reads its histogram, so
/// capstep's loop is compared with the operating system's reference on the same machine, period
/// and priority.
///
/// One run is one thread: `cyclictest -m -q -p PRIO -i PERIOD_US -h RANGE_US -l LOOPS [-a CPU]`.
/// Its -h output is 1 us bins, "# Min/Avg/Max Latencies" (whole us) and "# Histogram
/// Overflows"; parse_cyclictest_output() turns that into a LatencyHistogram (overflows kept as
/// counts with unknown exact value, min/max exact, sum from the printed average).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rt/latency_histogram.hpp"

namespace capstep::rt {

struct CyclictestOptions {
  std::string executable = "cyclictest";
  std::int64_t period_us = 1000;
  int priority = 0;  ///< 0: cyclictest's default policy (no -p)
  int cpu = -1;      ///< -a CPU when >= 0
  std::int64_t histogram_range_us = 10'000;
  std::uint64_t loops = 1000;
  bool lock_memory = true;  ///< -m
};

/// argv (without argv[0]) for one run.
std::vector<std::string> cyclictest_arguments(const CyclictestOptions& options);

/// What one cyclictest run printed.
struct CyclictestRun {
  std::uint64_t samples = 0;  ///< histogram total + overflows
  std::uint64_t overflows = 0;
  std::int64_t min_us = 0;
  std::int64_t avg_us = 0;
  std::int64_t max_us = 0;
};

/// Parses single-thread `-q -h` output and merges its samples into `into`; throws
/// std::runtime_error quoting what is missing when the text is not such output.
CyclictestRun parse_cyclictest_output(std::string_view output, LatencyHistogram& into);

/// Runs cyclictest and returns its output (stdout and stderr). Throws std::runtime_error when it
/// is not installed (naming the Debian package) or exits non-zero (quoting its output).
std::string run_cyclictest(const CyclictestOptions& options);

}  // namespace capstep::rt
