#pragma once
/// Deadline arithmetic and overrun accounting of a periodic loop, free of any clock: the caller
/// passes the times, so tests drive it with a fake clock and the real loop with CLOCK_MONOTONIC.
///
/// Model (cyclictest's, with the skips counted instead of hidden):
/// - deadlines are absolute: d_0 = start + T, d_{k+1} = d_k + T, never re-based on wake-up times,
///   so latency does not accumulate into drift;
/// - wake-up latency of a cycle = wake time - its deadline; a wake-up is *late* when its latency
///   exceeds `late_threshold_ns`;
/// - when a cycle ends after the next deadline, that deadline (and any further one already past)
///   is *skipped*: the loop does not run a burst of catch-up cycles, it moves to the first
///   deadline still ahead and counts every period it dropped, plus one *overrun* for the cycle.
/// All functions are noexcept, O(1) and allocation-free.
#include <cstdint>

namespace capstep::rt {

/// Running totals of one schedule.
struct ScheduleCounters {
  std::uint64_t cycles = 0;           ///< wake-ups handled
  std::uint64_t late_wakeups = 0;     ///< wake-ups later than the late threshold
  std::uint64_t overrun_cycles = 0;   ///< cycles that ended after the next deadline
  std::uint64_t skipped_periods = 0;  ///< deadlines dropped because they had already passed
  std::int64_t max_latency_ns = 0;
};

/// What one wake-up looked like.
struct WakeResult {
  std::uint64_t cycle = 0;  ///< 0 for the first wake-up
  std::int64_t deadline_ns = 0;
  std::int64_t latency_ns = 0;  ///< wake - deadline
  bool late = false;
};

class DeadlineSchedule {
 public:
  /// `period_ns` > 0; `late_threshold_ns` >= 0 (a wake-up is late when latency > threshold).
  constexpr DeadlineSchedule(std::int64_t period_ns, std::int64_t late_threshold_ns) noexcept
      : period_ns_(period_ns), late_threshold_ns_(late_threshold_ns) {}

  /// Sets the first deadline one period after `now_ns`.
  constexpr void start(std::int64_t now_ns) noexcept { start_at(now_ns + period_ns_); }
  /// Sets the first deadline to `first_deadline_ns` (aligned starts).
  constexpr void start_at(std::int64_t first_deadline_ns) noexcept {
    deadline_ns_ = first_deadline_ns;
    counters_ = ScheduleCounters{};
  }

  /// The absolute time to sleep until.
  constexpr std::int64_t deadline_ns() const noexcept { return deadline_ns_; }
  constexpr std::int64_t period_ns() const noexcept { return period_ns_; }

  /// Accounts the wake-up for the current deadline at `wake_ns`.
  constexpr WakeResult on_wake(std::int64_t wake_ns) noexcept {
    WakeResult r;
    r.cycle = counters_.cycles++;
    r.deadline_ns = deadline_ns_;
    r.latency_ns = wake_ns - deadline_ns_;
    r.late = r.latency_ns > late_threshold_ns_;
    if (r.late) ++counters_.late_wakeups;
    if (r.latency_ns > counters_.max_latency_ns) counters_.max_latency_ns = r.latency_ns;
    return r;
  }

  /// Accounts the end of the cycle at `end_ns` and advances to the next deadline still ahead
  /// (end_ns exactly on a deadline keeps it). Returns the periods skipped by this cycle.
  constexpr std::uint64_t on_cycle_end(std::int64_t end_ns) noexcept {
    deadline_ns_ += period_ns_;
    if (end_ns <= deadline_ns_) return 0;
    const auto skipped =
        static_cast<std::uint64_t>((end_ns - deadline_ns_ + period_ns_ - 1) / period_ns_);
    deadline_ns_ += static_cast<std::int64_t>(skipped) * period_ns_;
    counters_.skipped_periods += skipped;
    ++counters_.overrun_cycles;
    return skipped;
  }

  constexpr const ScheduleCounters& counters() const noexcept { return counters_; }

 private:
  std::int64_t period_ns_;
  std::int64_t late_threshold_ns_;
  std::int64_t deadline_ns_ = 0;
  ScheduleCounters counters_{};
};

/// One cycle as the loop body sees it.
struct CycleInfo {
  std::uint64_t cycle = 0;
  std::int64_t deadline_ns = 0;
  std::int64_t wake_ns = 0;
  std::int64_t latency_ns = 0;
};

/// Drives `schedule` with any clock: `clock.now()` -> ns and `clock.sleep_until(ns)`.
/// Per cycle: sleep to the deadline, read the clock once, `on_wake(info)` (bookkeeping right
/// after the wake-up), `body(info)`, read the clock, account the cycle end. Runs until
/// `keep_running()` returns false (checked before each sleep) or `max_cycles` (0 = no limit).
template <typename Clock, typename OnWake, typename Body, typename KeepRunning>
void run_schedule(DeadlineSchedule& schedule, Clock& clock, OnWake&& on_wake, Body&& body,
                  KeepRunning&& keep_running, std::uint64_t max_cycles) noexcept {
  schedule.start(clock.now());
  for (std::uint64_t n = 0; (max_cycles == 0 || n < max_cycles) && keep_running(); ++n) {
    clock.sleep_until(schedule.deadline_ns());
    const std::int64_t wake_ns = clock.now();
    const WakeResult w = schedule.on_wake(wake_ns);
    const CycleInfo info{w.cycle, w.deadline_ns, wake_ns, w.latency_ns};
    on_wake(info, w);
    body(info);
    schedule.on_cycle_end(clock.now());
  }
}

}  // namespace capstep::rt
