// PeriodicLoop: setup, per-cycle bookkeeping and the dedicated thread (see the header).
#include "rt/periodic_loop.hpp"

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "rt/allocation_counter.hpp"
#include "rt/stop_signal.hpp"

namespace capstep::rt {

void validate_loop_options(const LoopOptions& options) {
  if (options.period_ns <= 0) {
    throw std::invalid_argument("period must be positive (got " +
                                std::to_string(options.period_ns) + " ns), e.g. 1 ms");
  }
  if (options.histogram_range_us < 1) {
    throw std::invalid_argument("histogram range must be at least 1 us");
  }
  validate_realtime_options(options.realtime);
  if (options.thread_stack_bytes < options.realtime.prefault_stack_bytes + 64U * 1024U) {
    throw std::invalid_argument("thread stack (" + std::to_string(options.thread_stack_bytes) +
                                " bytes) must exceed the stack pre-fault (" +
                                std::to_string(options.realtime.prefault_stack_bytes) +
                                " bytes) by at least 64 KiB");
  }
}

namespace {
const LoopOptions& validated(const LoopOptions& options) {
  validate_loop_options(options);
  return options;
}
}  // namespace

PeriodicLoop::PeriodicLoop(const LoopOptions& options)
    : options_(validated(options)),
      schedule_(options.period_ns, options.late_threshold_ns >= 0 ? options.late_threshold_ns
                                                                  : options.period_ns / 10),
      histogram_(options.histogram_range_us, options.outlier_capacity) {}

PeriodicLoop::~PeriodicLoop() {
  if (thread_started_) {
    request_stop();
    join();
  }
}

void PeriodicLoop::begin_run() {
  stop_.store(false, std::memory_order_relaxed);
  histogram_.reset();  // a restarted loop reports its own run, like the schedule's counters
  report_ = RealtimeReport{};
  apply_process_settings(options_.realtime, dma_, report_);
  apply_thread_settings(options_.realtime, report_);
  if (options_.print_warnings) warn_missing_rights_once(report_);
  running_.store(true, std::memory_order_release);
}

void PeriodicLoop::note_wake(const CycleInfo& info, const WakeResult& wake) noexcept {
  histogram_.record(wake.latency_ns, info.cycle);
  if (info.cycle == options_.warmup_cycles) allocation_base_ = thread_allocation_count();
  if (info.cycle >= options_.warmup_cycles)
    allocations_.store(thread_allocation_count() - allocation_base_, std::memory_order_relaxed);
  const ScheduleCounters& c = schedule_.counters();
  cycles_.store(c.cycles, std::memory_order_relaxed);
  late_.store(c.late_wakeups, std::memory_order_relaxed);
  overruns_.store(c.overrun_cycles, std::memory_order_relaxed);
  skipped_.store(c.skipped_periods, std::memory_order_relaxed);
  max_latency_ns_.store(c.max_latency_ns, std::memory_order_relaxed);
  last_latency_ns_.store(wake.latency_ns, std::memory_order_relaxed);
}

void PeriodicLoop::end_run() noexcept {
  const ScheduleCounters& c = schedule_.counters();
  if (c.cycles > options_.warmup_cycles)
    allocations_.store(thread_allocation_count() - allocation_base_, std::memory_order_relaxed);
  cycles_.store(c.cycles, std::memory_order_relaxed);
  overruns_.store(c.overrun_cycles, std::memory_order_relaxed);
  skipped_.store(c.skipped_periods, std::memory_order_relaxed);
  running_.store(false, std::memory_order_release);
}

bool PeriodicLoop::keep_running() const noexcept {
  if (stop_.load(std::memory_order_relaxed)) return false;
  return !(options_.stop_on_signal && stop_signal_received());
}

LoopStats PeriodicLoop::stats() const noexcept {
  LoopStats s;
  s.running = running_.load(std::memory_order_acquire);
  s.cycles = cycles_.load(std::memory_order_relaxed);
  s.late_wakeups = late_.load(std::memory_order_relaxed);
  s.overrun_cycles = overruns_.load(std::memory_order_relaxed);
  s.skipped_periods = skipped_.load(std::memory_order_relaxed);
  s.allocations_after_warmup = allocations_.load(std::memory_order_relaxed);
  s.max_latency_ns = max_latency_ns_.load(std::memory_order_relaxed);
  s.last_latency_ns = last_latency_ns_.load(std::memory_order_relaxed);
  return s;
}

void* PeriodicLoop::thread_entry(void* self) {
  static_cast<PeriodicLoop*>(self)->thread_main_();
  return nullptr;
}

void PeriodicLoop::start_thread(std::function<void()> main) {
  if (thread_started_) throw std::logic_error("PeriodicLoop::start: already started");
  thread_main_ = std::move(main);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, options_.thread_stack_bytes);
  const int rc = pthread_create(&thread_, &attr, &PeriodicLoop::thread_entry, this);
  pthread_attr_destroy(&attr);
  if (rc != 0) throw std::system_error(rc, std::generic_category(), "pthread_create (loop thread)");
  thread_started_ = true;
}

void PeriodicLoop::join() {
  if (!thread_started_) return;
  pthread_join(thread_, nullptr);
  thread_started_ = false;
}

}  // namespace capstep::rt
