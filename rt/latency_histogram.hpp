#pragma once
/// Latency histogram in the manner of cyclictest: 1 us bins from 0 up to a configurable range,
/// samples at or above the range counted as overflows and kept exactly (value and cycle index) in
/// a preallocated outlier buffer; min, mean, max exact; percentiles from the bins.
///
/// Contract:
/// - Construction allocates (bins, outlier buffer); record() never allocates, never locks and is
///   O(1): safe in the loop.
/// - One writer thread calls record()/add_bin_count()/merge()/reset(). Any thread may read
///   (count(), summary(), copy_to(), ...) while the writer records: every field is a relaxed
///   atomic with one writer, and outliers are published with release/acquire, so a reader gets a
///   race-free snapshot that is at most a few samples behind (bins and count may disagree by the
///   samples recorded during the read).
/// - Percentile p: the smallest value v such that at least ceil(p * n) samples are <= v; values
///   inside the range are reported as their bin's lower edge in whole us (like cyclictest's),
///   overflowed ones exactly when all of them were kept.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace capstep::rt {

/// One sample at or above the histogram range.
struct LatencyOutlier {
  std::int64_t value_ns = 0;
  std::uint64_t cycle = 0;  ///< cycle index of the sample (0 = first cycle)
};

/// A report of one histogram (values in us; computed off the loop, may allocate).
struct LatencySummary {
  std::uint64_t count = 0;
  double min_us = 0.0;
  double mean_us = 0.0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double p99_9_us = 0.0;
  double max_us = 0.0;
  std::uint64_t overflows = 0;         ///< samples >= range
  std::uint64_t outliers_lost = 0;     ///< overflows whose exact value was not kept
  bool percentiles_saturated = false;  ///< a percentile fell on an overflow not kept exactly
};

class LatencyHistogram {
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  static_assert(std::atomic<std::int64_t>::is_always_lock_free);

 public:
  /// `range_us` bins of 1 us (>= 1); `outlier_capacity` exact overflow samples kept.
  explicit LatencyHistogram(std::int64_t range_us = 1000, std::size_t outlier_capacity = 1024);
  LatencyHistogram(const LatencyHistogram& other);
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  /// Writer: adds one sample (ns; negative values land in bin 0 but stay exact in min).
  void record(std::int64_t value_ns, std::uint64_t cycle) noexcept;
  /// Writer: adds `n` samples of whole-us value `bin_us` without exact values (imports of other
  /// tools' histograms). Values >= range count as overflows whose exact value is unknown.
  void add_bin_count(std::int64_t bin_us, std::uint64_t n) noexcept;
  /// Writer: overrides the exact extremes and sum after add_bin_count imports.
  void set_exact_stats(std::int64_t min_ns, std::int64_t max_ns, std::int64_t sum_ns) noexcept;
  /// Writer: adds every sample of `other` (extra bins of a larger range fold into overflow).
  /// Outliers beyond this buffer's capacity are counted as lost; their cycle indices are shifted
  /// by `cycle_offset` (merging consecutive measurement slices).
  void merge(const LatencyHistogram& other, std::uint64_t cycle_offset = 0) noexcept;
  /// Writer: forgets every sample.
  void reset() noexcept;

  // ---- readers, any thread -----------------------------------------------------------------
  std::int64_t range_us() const noexcept { return range_us_; }
  std::size_t outlier_capacity() const noexcept { return outlier_capacity_; }
  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  std::int64_t min_ns() const noexcept { return min_ns_.load(std::memory_order_relaxed); }
  std::int64_t max_ns() const noexcept { return max_ns_.load(std::memory_order_relaxed); }
  std::int64_t sum_ns() const noexcept { return sum_ns_.load(std::memory_order_relaxed); }
  double mean_ns() const noexcept;
  std::uint64_t bin(std::int64_t us) const noexcept {
    return bins_[static_cast<std::size_t>(us)].load(std::memory_order_relaxed);
  }
  std::uint64_t overflows() const noexcept { return overflows_.load(std::memory_order_relaxed); }
  std::uint64_t outliers_lost() const noexcept {
    return outliers_lost_.load(std::memory_order_relaxed);
  }
  /// Exact outliers kept so far, in recording order.
  std::vector<LatencyOutlier> outliers() const;
  /// Samples whose value is >= `threshold_us` (bins plus overflows).
  std::uint64_t count_at_or_above_us(std::int64_t threshold_us) const noexcept;
  /// Percentile in us, `p` in (0, 1].
  double percentile_us(double p, bool* saturated = nullptr) const;
  LatencySummary summary() const;

 private:
  void push_outlier(std::int64_t value_ns, std::uint64_t cycle) noexcept;
  void note_extremes(std::int64_t value_ns) noexcept;
  static void bump(std::atomic<std::uint64_t>& a, std::uint64_t n) noexcept {
    a.store(a.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }

  std::int64_t range_us_;
  std::size_t outlier_capacity_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> bins_;
  std::unique_ptr<LatencyOutlier[]> outlier_buffer_;
  std::atomic<std::size_t> outlier_count_{0};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> overflows_{0};
  std::atomic<std::uint64_t> outliers_lost_{0};
  std::atomic<std::int64_t> min_ns_;
  std::atomic<std::int64_t> max_ns_;
  std::atomic<std::int64_t> sum_ns_{0};
};

}  // namespace capstep::rt
