// LatencyHistogram: recording (loop side, no allocation) and reporting (any thread).
#include "rt/latency_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace capstep::rt {
namespace {
constexpr std::int64_t kNoMin = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kNoMax = std::numeric_limits<std::int64_t>::min();
}  // namespace

LatencyHistogram::LatencyHistogram(std::int64_t range_us, std::size_t outlier_capacity)
    : range_us_(range_us), outlier_capacity_(outlier_capacity), min_ns_(kNoMin), max_ns_(kNoMax) {
  if (range_us < 1 || range_us > 100'000'000) {
    throw std::invalid_argument("latency histogram range must be 1..100000000 us");
  }
  bins_ = std::make_unique<std::atomic<std::uint64_t>[]>(static_cast<std::size_t>(range_us));
  outlier_buffer_ = std::make_unique<LatencyOutlier[]>(outlier_capacity);
}

LatencyHistogram::LatencyHistogram(const LatencyHistogram& other)
    : LatencyHistogram(other.range_us_, other.outlier_capacity_) {
  merge(other);
}

void LatencyHistogram::note_extremes(std::int64_t value_ns) noexcept {
  if (value_ns < min_ns_.load(std::memory_order_relaxed))
    min_ns_.store(value_ns, std::memory_order_relaxed);
  if (value_ns > max_ns_.load(std::memory_order_relaxed))
    max_ns_.store(value_ns, std::memory_order_relaxed);
}

void LatencyHistogram::push_outlier(std::int64_t value_ns, std::uint64_t cycle) noexcept {
  const std::size_t n = outlier_count_.load(std::memory_order_relaxed);
  if (n < outlier_capacity_) {
    outlier_buffer_[n] = LatencyOutlier{value_ns, cycle};
    outlier_count_.store(n + 1, std::memory_order_release);  // publishes the entry to readers
  } else {
    bump(outliers_lost_, 1);
  }
}

void LatencyHistogram::record(std::int64_t value_ns, std::uint64_t cycle) noexcept {
  const std::int64_t us = value_ns > 0 ? value_ns / 1000 : 0;
  if (us < range_us_) {
    bump(bins_[static_cast<std::size_t>(us)], 1);
  } else {
    bump(overflows_, 1);
    push_outlier(value_ns, cycle);
  }
  note_extremes(value_ns);
  sum_ns_.store(sum_ns_.load(std::memory_order_relaxed) + value_ns, std::memory_order_relaxed);
  bump(count_, 1);
}

void LatencyHistogram::add_bin_count(std::int64_t bin_us, std::uint64_t n) noexcept {
  if (n == 0) return;
  if (bin_us < 0) bin_us = 0;
  if (bin_us < range_us_) {
    bump(bins_[static_cast<std::size_t>(bin_us)], n);
  } else {
    bump(overflows_, n);
    bump(outliers_lost_, n);
  }
  note_extremes(bin_us * 1000);
  sum_ns_.store(
      sum_ns_.load(std::memory_order_relaxed) + bin_us * 1000 * static_cast<std::int64_t>(n),
      std::memory_order_relaxed);
  bump(count_, n);
}

void LatencyHistogram::set_exact_stats(std::int64_t min_ns, std::int64_t max_ns,
                                       std::int64_t sum_ns) noexcept {
  min_ns_.store(min_ns, std::memory_order_relaxed);
  max_ns_.store(max_ns, std::memory_order_relaxed);
  sum_ns_.store(sum_ns, std::memory_order_relaxed);
}

void LatencyHistogram::merge(const LatencyHistogram& other, std::uint64_t cycle_offset) noexcept {
  const std::int64_t common = std::min(range_us_, other.range_us_);
  for (std::int64_t us = 0; us < common; ++us)
    bump(bins_[static_cast<std::size_t>(us)], other.bin(us));
  // Bins of a wider histogram beyond our range become overflows of unknown exact value.
  std::uint64_t folded = 0;
  for (std::int64_t us = common; us < other.range_us_; ++us) folded += other.bin(us);
  bump(overflows_, folded + other.overflows());
  bump(outliers_lost_, folded + other.outliers_lost());
  const std::size_t n = other.outlier_count_.load(std::memory_order_acquire);
  for (std::size_t i = 0; i < n; ++i)
    push_outlier(other.outlier_buffer_[i].value_ns, other.outlier_buffer_[i].cycle + cycle_offset);
  if (other.count() > 0) {
    note_extremes(other.min_ns());
    note_extremes(other.max_ns());
  }
  sum_ns_.store(sum_ns_.load(std::memory_order_relaxed) + other.sum_ns(),
                std::memory_order_relaxed);
  bump(count_, other.count());
}

void LatencyHistogram::reset() noexcept {
  for (std::int64_t us = 0; us < range_us_; ++us)
    bins_[static_cast<std::size_t>(us)].store(0, std::memory_order_relaxed);
  outlier_count_.store(0, std::memory_order_release);
  count_.store(0, std::memory_order_relaxed);
  overflows_.store(0, std::memory_order_relaxed);
  outliers_lost_.store(0, std::memory_order_relaxed);
  min_ns_.store(kNoMin, std::memory_order_relaxed);
  max_ns_.store(kNoMax, std::memory_order_relaxed);
  sum_ns_.store(0, std::memory_order_relaxed);
}

double LatencyHistogram::mean_ns() const noexcept {
  const std::uint64_t n = count();
  return n == 0 ? 0.0 : static_cast<double>(sum_ns()) / static_cast<double>(n);
}

std::vector<LatencyOutlier> LatencyHistogram::outliers() const {
  const std::size_t n = outlier_count_.load(std::memory_order_acquire);
  return std::vector<LatencyOutlier>(outlier_buffer_.get(), outlier_buffer_.get() + n);
}

std::uint64_t LatencyHistogram::count_at_or_above_us(std::int64_t threshold_us) const noexcept {
  std::uint64_t n = overflows();
  for (std::int64_t us = std::max<std::int64_t>(threshold_us, 0); us < range_us_; ++us)
    n += bin(us);
  if (threshold_us > range_us_) {
    // Only exact outliers can be split at a threshold beyond the range.
    n = 0;
    const std::size_t kept = outlier_count_.load(std::memory_order_acquire);
    for (std::size_t i = 0; i < kept; ++i) n += outlier_buffer_[i].value_ns >= threshold_us * 1000;
    n += outliers_lost();
  }
  return n;
}

double LatencyHistogram::percentile_us(double p, bool* saturated) const {
  if (saturated != nullptr) *saturated = false;
  std::uint64_t in_range = 0;
  for (std::int64_t us = 0; us < range_us_; ++us) in_range += bin(us);
  const std::uint64_t total = in_range + overflows();
  if (total == 0) return 0.0;
  p = std::clamp(p, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(total) - 1e-9)));
  if (rank <= in_range) {
    std::uint64_t cumulative = 0;
    for (std::int64_t us = 0; us < range_us_; ++us) {
      cumulative += bin(us);
      if (cumulative >= rank) return static_cast<double>(us);
    }
  }
  std::vector<LatencyOutlier> kept = outliers();
  const std::uint64_t index = rank - in_range - 1;
  if (outliers_lost() == 0 && index < kept.size()) {
    std::nth_element(
        kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(index), kept.end(),
        [](const LatencyOutlier& a, const LatencyOutlier& b) { return a.value_ns < b.value_ns; });
    return static_cast<double>(kept[index].value_ns) / 1000.0;
  }
  if (saturated != nullptr) *saturated = true;
  return static_cast<double>(range_us_);  // a lower bound: the exact value was not kept
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count();
  s.overflows = overflows();
  s.outliers_lost = outliers_lost();
  if (s.count == 0) return s;
  s.min_us = static_cast<double>(min_ns()) / 1000.0;
  s.max_us = static_cast<double>(max_ns()) / 1000.0;
  s.mean_us = mean_ns() / 1000.0;
  bool sat = false;
  s.p50_us = percentile_us(0.50, &sat);
  s.percentiles_saturated |= sat;
  s.p99_us = percentile_us(0.99, &sat);
  s.percentiles_saturated |= sat;
  s.p99_9_us = percentile_us(0.999, &sat);
  s.percentiles_saturated |= sat;
  return s;
}

}  // namespace capstep::rt
