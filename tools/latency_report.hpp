#pragma once
// Output of `capstep latency`: the summary table, the JSON summary, the histogram CSV and plot.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rt/latency_histogram.hpp"

namespace capstep::tools {

/// One measured side (capstep's loop, or cyclictest) as reported.
struct LatencySide {
  std::string name;
  const rt::LatencyHistogram* histogram = nullptr;
  std::uint64_t overruns = 0;                     ///< cycles that ran into the next period
  std::uint64_t skipped_periods = 0;              ///< capstep only (cyclictest skips silently)
  std::uint64_t late_wakeups = 0;                 ///< capstep only
  std::optional<std::uint64_t> loop_allocations;  ///< capstep only
};

/// capstep / cyclictest for p99, p99.9 and max (nullopt where cyclictest's value is 0).
struct LatencyRatios {
  std::optional<double> p99, p99_9, max;
};
LatencyRatios latency_ratios(const rt::LatencySummary& capstep, const rt::LatencySummary& other);

/// The table printed to stdout.
void print_latency_table(const std::vector<LatencySide>& sides, const LatencyRatios* ratios);

/// JSON summary: `header_json` (already formatted members, no braces), then one object per
/// side keyed by name, then "ratio" when given.
void write_latency_json(const std::string& path, const std::string& header_json,
                        const std::vector<LatencySide>& sides, const LatencyRatios* ratios);

/// `<dir>/latency_histogram.csv` (counts and tail fractions per side), its plots
/// `latency_histogram.png` and `latency_tail.png` (+ `.gp` scripts), `latency_outliers.csv`.
void write_latency_histograms(const std::string& dir, const std::vector<LatencySide>& sides,
                              const std::string& title);

}  // namespace capstep::tools
