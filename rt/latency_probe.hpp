#pragma once
/// Wake-up latency measurement the way cyclictest does it: a PeriodicLoop with an empty body on
/// its own thread, latency = wake time - absolute deadline, 1 us histogram with exact outliers.
/// Measurements can be split into slices (to interleave with another tool's slices); the probe
/// merges them and keeps cycle numbers global across slices.
///
/// The measured body allocates nothing and the probe proves it: totals().loop_allocations counts
/// every heap allocation on the loop thread from its first wake-up to its end.
#include <cstdint>

#include "rt/latency_histogram.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/realtime_setup.hpp"
#include "rt/stage_timing.hpp"

namespace capstep::rt {

struct LatencyProbeOptions {
  std::int64_t period_ns = 1'000'000;
  RealtimeOptions realtime = RealtimeOptions::full(0);
  std::int64_t histogram_range_us = 10'000;
  std::size_t outlier_capacity = 4096;
  bool print_warnings = true;
};

/// Sums over every slice run so far.
struct LatencyProbeTotals {
  std::uint64_t cycles = 0;
  std::uint64_t late_wakeups = 0;      ///< latency > period / 10
  std::uint64_t overrun_cycles = 0;    ///< cycles that ended after the next deadline
  std::uint64_t skipped_periods = 0;   ///< deadlines dropped after overruns
  std::uint64_t loop_allocations = 0;  ///< heap allocations on the loop thread while measuring
  std::uint64_t slices = 0;
  RealtimeReport realtime{};  ///< of the last slice
};

/// Work run in every measured cycle right after the wake-up (for example the control cycle's
/// compute on recorded sensor data), so the probe reports its compute time beside the wake-up
/// latency. Runs on the loop thread: noexcept, allocation-free (the probe counts allocations).
class LatencyWorkload {
 public:
  virtual ~LatencyWorkload() = default;
  virtual void run_cycle(std::uint64_t cycle) noexcept = 0;
};

class LatencyProbe {
 public:
  /// Validates (std::invalid_argument naming the field) and allocates the merged histogram.
  explicit LatencyProbe(const LatencyProbeOptions& options);

  /// Measures `cycles` wake-ups on a fresh loop thread with the real-time settings and merges
  /// them. Returns false when a stop signal ended the slice early (its samples are kept).
  bool run_slice(std::uint64_t cycles);

  const LatencyHistogram& histogram() const noexcept { return merged_; }
  /// `workload` (nullptr: none, the default) runs in every later cycle; it must outlive the
  /// slices. Its compute time per cycle goes into compute_histogram().
  void set_workload(LatencyWorkload* workload) noexcept { workload_ = workload; }
  const LatencyHistogram& compute_histogram() const noexcept { return compute_; }
  const LatencyProbeTotals& totals() const noexcept { return totals_; }
  const LatencyProbeOptions& options() const noexcept { return options_; }

 private:
  LoopOptions loop_options(std::uint64_t cycles) const;

  LatencyProbeOptions options_;
  LatencyHistogram merged_;
  LatencyHistogram compute_;
  LatencyWorkload* workload_ = nullptr;
  LatencyProbeTotals totals_{};
};

}  // namespace capstep::rt
