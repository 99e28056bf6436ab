// LatencyProbe: slices of a PeriodicLoop (empty body, or a timed workload), merged.
#include "rt/latency_probe.hpp"

#include "rt/clock.hpp"
#include "rt/stop_signal.hpp"

namespace capstep::rt {

LatencyProbe::LatencyProbe(const LatencyProbeOptions& options)
    : options_(options),
      merged_(options.histogram_range_us, options.outlier_capacity),
      compute_(options.histogram_range_us, options.outlier_capacity) {
  validate_loop_options(loop_options(1));
}

LoopOptions LatencyProbe::loop_options(std::uint64_t cycles) const {
  LoopOptions o;
  o.period_ns = options_.period_ns;
  o.realtime = options_.realtime;
  o.max_cycles = cycles;
  o.warmup_cycles = 0;  // the probe's body has nothing to warm up: count from the first wake-up
  o.histogram_range_us = options_.histogram_range_us;
  o.outlier_capacity = options_.outlier_capacity;
  o.print_warnings = options_.print_warnings;
  return o;
}

bool LatencyProbe::run_slice(std::uint64_t cycles) {
  if (cycles == 0) return true;
  PeriodicLoop loop(loop_options(cycles));
  // The measured cycle: nothing between the wake-up timestamp and the next sleep but the
  // loop's own bookkeeping (histogram bin, counters) and the workload, if any, timed.
  const std::uint64_t offset = totals_.cycles;
  auto body = [this, offset](const CycleInfo& info) noexcept {
    if (workload_ == nullptr) return;
    const std::int64_t t0 = monotonic_now_ns();
    workload_->run_cycle(offset + info.cycle);
    compute_.record(monotonic_now_ns() - t0, offset + info.cycle);
  };
  loop.start(body);
  loop.join();
  const LoopStats s = loop.stats();
  merged_.merge(loop.latency(), totals_.cycles);
  totals_.cycles += s.cycles;
  totals_.late_wakeups += s.late_wakeups;
  totals_.overrun_cycles += s.overrun_cycles;
  totals_.skipped_periods += s.skipped_periods;
  totals_.loop_allocations += s.allocations_after_warmup;
  totals_.realtime = loop.realtime_report();
  ++totals_.slices;
  return s.cycles == cycles || !stop_signal_received();
}

}  // namespace capstep::rt
