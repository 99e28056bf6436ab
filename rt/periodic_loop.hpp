#pragma once
/// The periodic real-time loop: absolute CLOCK_MONOTONIC deadlines (clock_nanosleep TIMER_ABSTIME,
/// resumed on EINTR), SCHED_FIFO, affinity, mlockall, stack pre-fault and malloc tuning from
/// options; every wake-up latency recorded in a histogram, every late wake-up and every skipped
/// period counted (rt/deadline_schedule.hpp), allocations after warm-up counted.
///
/// Use:
///   PeriodicLoop loop(options);            // validates, allocates; throws std::invalid_argument
///   auto body = [&](const CycleInfo& c) noexcept { ... };  // the cycle: no allocation, no lock
///   loop.start(body);                      // on a dedicated thread with the RT attributes
///   ... loop.stats(), loop.latency() from any thread ...
///   loop.request_stop(); loop.join();      // or SIGINT/SIGTERM (install_stop_signal_handlers)
/// or `loop.run(body)` to run on the calling thread until stopped or `max_cycles`.
///
/// Per cycle the loop does, in order: sleep to the deadline, read the clock, record the latency,
/// publish the counters (relaxed atomics), run the body, read the clock, account the cycle end.
/// Missing real-time rights never stop the loop: one warning per process (realtime_setup.hpp).
#include <pthread.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <type_traits>

#include "rt/clock.hpp"
#include "rt/deadline_schedule.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/realtime_setup.hpp"

namespace capstep::rt {

struct LoopOptions {
  std::int64_t period_ns = 1'000'000;
  RealtimeOptions realtime{};
  std::int64_t late_threshold_ns = -1;     ///< wake-up later than this is late; < 0: period / 10
  std::uint64_t max_cycles = 0;            ///< stop after this many cycles; 0 = until stopped
  std::uint64_t warmup_cycles = 1;         ///< allocations are counted from this cycle's wake-up on
  std::int64_t histogram_range_us = 1000;  ///< 1 us bins up to this; beyond: exact outliers
  std::size_t outlier_capacity = 1024;
  /// Stack of the thread start() creates; must exceed realtime.prefault_stack_bytes by 64 KiB.
  /// Kept small because with mlockall(MCL_FUTURE) the whole stack is locked and counts against
  /// RLIMIT_MEMLOCK.
  std::size_t thread_stack_bytes = 2U * 1024U * 1024U;
  bool stop_on_signal = true;  ///< also stop when rt::stop_signal_received()
  bool print_warnings = true;  ///< print the missing-rights warning (once per process)
};

/// Throws std::invalid_argument naming the bad field (period <= 0, the realtime options, ...).
void validate_loop_options(const LoopOptions& options);

/// Counters of a loop, readable from any thread at any time (a snapshot, up to one cycle old).
struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t late_wakeups = 0;
  std::uint64_t overrun_cycles = 0;
  std::uint64_t skipped_periods = 0;
  std::uint64_t allocations_after_warmup = 0;  ///< heap allocations on the loop thread
  std::int64_t max_latency_ns = 0;
  std::int64_t last_latency_ns = 0;
  bool running = false;
};

class PeriodicLoop {
 public:
  explicit PeriodicLoop(const LoopOptions& options);
  ~PeriodicLoop();  ///< requests stop and joins a thread started with start()
  PeriodicLoop(const PeriodicLoop&) = delete;
  PeriodicLoop& operator=(const PeriodicLoop&) = delete;

  /// Runs on the calling thread until stopped. `body(const CycleInfo&)` must be noexcept.
  template <typename Body>
  void run(Body& body);
  /// Runs on a new thread (stack large enough for the pre-fault), applying the thread settings
  /// there. `body` must outlive join(). Throws std::system_error if the thread cannot start.
  template <typename Body>
  void start(Body& body);
  void join();

  /// Asks the loop to stop before its next sleep (any thread; async-signal-safe).
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  LoopStats stats() const noexcept;
  /// Wake-up latency histogram (ns samples, 1 us bins); safe to read while running.
  const LatencyHistogram& latency() const noexcept { return histogram_; }
  /// What the real-time setup achieved; valid once stats().running is true, or after join().
  const RealtimeReport& realtime_report() const noexcept { return report_; }
  const LoopOptions& options() const noexcept { return options_; }

 private:
  void begin_run();
  void end_run() noexcept;
  void note_wake(const CycleInfo& info, const WakeResult& wake) noexcept;
  bool keep_running() const noexcept;
  void start_thread(std::function<void()> main);
  static void* thread_entry(void* self);

  LoopOptions options_;
  DeadlineSchedule schedule_;
  LatencyHistogram histogram_;
  RealtimeReport report_{};
  CpuDmaLatencyRequest dma_;
  std::uint64_t allocation_base_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> cycles_{0}, late_{0}, overruns_{0}, skipped_{0}, allocations_{0};
  std::atomic<std::int64_t> max_latency_ns_{0}, last_latency_ns_{0};
  std::function<void()> thread_main_;
  pthread_t thread_{};
  bool thread_started_ = false;
};

template <typename Body>
void PeriodicLoop::run(Body& body) {
  static_assert(std::is_nothrow_invocable_v<Body&, const CycleInfo&>,
                "the loop body must be noexcept: void(const CycleInfo&) noexcept");
  begin_run();
  MonotonicClock clock;
  run_schedule(
      schedule_, clock, [this](const CycleInfo& info, const WakeResult& w) { note_wake(info, w); },
      [&body](const CycleInfo& info) { body(info); }, [this] { return keep_running(); },
      options_.max_cycles);
  end_run();
}

template <typename Body>
void PeriodicLoop::start(Body& body) {
  start_thread([this, &body] { run(body); });
}

}  // namespace capstep::rt
