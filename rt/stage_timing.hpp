#pragma once
/// Compute-time histograms per named stage of a cycle (read, estimate, balance, write, ...), so a
/// report can show where the cycle's budget goes next to its wake-up latency.
///
/// Names and histograms are allocated at construction; the loop only calls StageTimer::lap(),
/// which reads the clock once and records into a preallocated histogram (no allocation, no lock).
/// Histograms follow LatencyHistogram's single-writer / any-reader contract.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rt/clock.hpp"
#include "rt/latency_histogram.hpp"

namespace capstep::rt {

class StageTimings {
 public:
  /// One histogram per stage name, 1 us bins up to `range_us`.
  explicit StageTimings(std::vector<std::string> names, std::int64_t range_us = 1000,
                        std::size_t outlier_capacity = 256)
      : names_(std::move(names)) {
    histograms_.reserve(names_.size());
    for (std::size_t i = 0; i < names_.size(); ++i)
      histograms_.push_back(std::make_unique<LatencyHistogram>(range_us, outlier_capacity));
  }
  std::size_t size() const noexcept { return names_.size(); }
  const std::string& name(std::size_t stage) const noexcept { return names_[stage]; }
  LatencyHistogram& histogram(std::size_t stage) noexcept { return *histograms_[stage]; }
  const LatencyHistogram& histogram(std::size_t stage) const noexcept {
    return *histograms_[stage];
  }
  /// Loop: records one stage's duration.
  void record(std::size_t stage, std::int64_t duration_ns, std::uint64_t cycle) noexcept {
    histograms_[stage]->record(duration_ns, cycle);
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<LatencyHistogram>> histograms_;
};

/// Loop: times consecutive stages of one cycle. `StageTimer t(timings, cycle, wake_ns);
/// read(); t.lap(kRead); update(); t.lap(kUpdate); ...`
class StageTimer {
 public:
  StageTimer(StageTimings& timings, std::uint64_t cycle, std::int64_t start_ns) noexcept
      : timings_(timings), cycle_(cycle), last_ns_(start_ns) {}
  /// Records the time since the previous lap (or the start) for `stage`; returns now.
  std::int64_t lap(std::size_t stage) noexcept {
    const std::int64_t now = monotonic_now_ns();
    timings_.record(stage, now - last_ns_, cycle_);
    last_ns_ = now;
    return now;
  }

 private:
  StageTimings& timings_;
  std::uint64_t cycle_;
  std::int64_t last_ns_;
};

}  // namespace capstep::rt
