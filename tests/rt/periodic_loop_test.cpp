// PeriodicLoop on the real clock: option validation, cycle counting, allocation detection in the
// body, the dedicated thread with concurrent stats readers, stop by signal, overrun accounting.
// Timing is only bounded from one side (an overrun of 3 periods skips at least 2), never asserted.
#include "rt/periodic_loop.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rt/stop_signal.hpp"

namespace capstep::rt {
namespace {

LoopOptions quick(std::uint64_t cycles) {
  LoopOptions o;
  o.period_ns = 200'000;
  o.max_cycles = cycles;
  o.print_warnings = false;
  return o;
}

std::string error_of(const LoopOptions& o) {
  try {
    validate_loop_options(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(RtPeriodicLoop, RejectsBadOptionsWithClearMessages) {
  LoopOptions o = quick(1);
  o.period_ns = 0;
  EXPECT_NE(error_of(o).find("period must be positive"), std::string::npos) << error_of(o);
  o = quick(1);
  o.realtime.priority = 100;
  EXPECT_NE(error_of(o).find("1..99"), std::string::npos) << error_of(o);
  o.realtime.priority = -3;
  EXPECT_NE(error_of(o).find("out of range"), std::string::npos) << error_of(o);
  o = quick(1);
  o.realtime.cpu = 4000;
  EXPECT_NE(error_of(o).find("does not exist"), std::string::npos) << error_of(o);
  o.realtime.cpu = -2;
  EXPECT_NE(error_of(o).find("invalid"), std::string::npos) << error_of(o);
  o = quick(1);
  o.realtime.priority = 99;
  o.realtime.cpu = first_allowed_cpu();  // CPU 0 may be outside a CI runner's cpuset
  EXPECT_EQ(error_of(o), "");
  o = quick(1);
  o.realtime.prefault_stack_bytes = 4U * 1024U * 1024U;  // larger than the 2 MiB thread stack
  EXPECT_NE(error_of(o).find("must exceed the stack pre-fault"), std::string::npos) << error_of(o);
  LoopOptions bad = quick(1);
  bad.period_ns = -5;
  EXPECT_THROW(PeriodicLoop{bad}, std::invalid_argument);
}

TEST(RtPeriodicLoop, RunsExactlyMaxCyclesAndRecordsEveryWakeup) {
  PeriodicLoop loop(quick(50));
  std::uint64_t seen = 0;
  std::uint64_t last_cycle = 0;
  auto body = [&](const CycleInfo& c) noexcept {
    ++seen;
    last_cycle = c.cycle;
  };
  loop.run(body);
  const LoopStats s = loop.stats();
  EXPECT_EQ(seen, 50U);
  EXPECT_EQ(last_cycle, 49U);
  EXPECT_EQ(s.cycles, 50U);
  EXPECT_EQ(loop.latency().count(), 50U);
  EXPECT_GE(loop.latency().min_ns(), 0);  // TIMER_ABSTIME never wakes before the deadline
  EXPECT_FALSE(s.running);
  EXPECT_EQ(s.allocations_after_warmup, 0U);
}

TEST(RtPeriodicLoop, CatchesAllocationPlantedInBody) {
  PeriodicLoop loop(quick(20));
  std::vector<std::string> sink;
  auto body = [&](const CycleInfo& c) noexcept {
    if (c.cycle == 10) {
      try {
        sink.emplace_back("an allocation that must not hide in a loop");
      } catch (...) {
      }
    }
  };
  loop.run(body);
  EXPECT_GE(loop.stats().allocations_after_warmup, 1U);
}

TEST(RtPeriodicLoop, DedicatedThreadStatsReadableWhileRunning) {
  LoopOptions o = quick(0);
  o.realtime.prefault_stack_bytes = 128 * 1024;
  PeriodicLoop loop(o);
  std::atomic<std::uint64_t> body_cycles{0};
  auto body = [&](const CycleInfo&) noexcept {
    body_cycles.fetch_add(1, std::memory_order_relaxed);
  };
  loop.start(body);
  std::uint64_t last = 0;
  while (loop.stats().cycles < 30) {
    const LoopStats s = loop.stats();
    EXPECT_GE(s.cycles, last);
    last = s.cycles;
    (void)loop.latency().summary();  // concurrent reader of the histogram
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  EXPECT_TRUE(loop.stats().running);
  EXPECT_EQ(loop.realtime_report().stack_prefaulted_bytes, 128U * 1024U);
  loop.request_stop();
  loop.join();
  const LoopStats s = loop.stats();
  EXPECT_FALSE(s.running);
  EXPECT_EQ(s.cycles, body_cycles.load());
  EXPECT_EQ(loop.latency().count(), s.cycles);
}

TEST(RtPeriodicLoop, StopsCleanlyOnSigterm) {
  install_stop_signal_handlers();
  clear_stop_signal();
  PeriodicLoop loop(quick(0));
  auto body = [](const CycleInfo&) noexcept {};
  loop.start(body);
  while (loop.stats().cycles < 5) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(std::raise(SIGTERM), 0);
  loop.join();  // returns only because the handler's flag ended the loop
  EXPECT_TRUE(stop_signal_received());
  EXPECT_FALSE(loop.stats().running);
  EXPECT_EQ(stop_signals_received(), 1);
  ASSERT_EQ(std::raise(SIGINT), 0);  // a second signal is counted (shutdown: torque off now)
  EXPECT_EQ(stop_signals_received(), 2);
  clear_stop_signal();
  EXPECT_EQ(stop_signals_received(), 0);
  request_process_stop();
  EXPECT_EQ(stop_signals_received(), 0) << "a programmatic stop is no signal";
  clear_stop_signal();
}

TEST(RtPeriodicLoop, OverrunningCycleSkipsPeriodsAndCountsThem) {
  LoopOptions o = quick(6);
  o.period_ns = 1'000'000;
  PeriodicLoop loop(o);
  auto body = [&](const CycleInfo& c) noexcept {
    if (c.cycle == 2) {
      // Busy for 3 periods: at least the next two deadlines pass while we compute.
      const std::int64_t until = monotonic_now_ns() + 3 * o.period_ns;
      while (monotonic_now_ns() < until) {
      }
    }
  };
  loop.run(body);
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.cycles, 6U);
  EXPECT_GE(s.overrun_cycles, 1U);
  EXPECT_GE(s.skipped_periods, 2U);
}

TEST(RtRealtimeSetup, SchedFifoIsAppliedOrReportedMissing) {
  LoopOptions o = quick(3);
  o.realtime.priority = 1;
  PeriodicLoop loop(o);
  auto body = [](const CycleInfo&) noexcept {};
  loop.start(body);
  loop.join();
  const RealtimeReport& r = loop.realtime_report();
  EXPECT_NE(r.sched_fifo, (r.missing & kMissingRtPrio) != 0);
  EXPECT_EQ(loop.stats().cycles, 3U);  // runs either way
}

TEST(RtRealtimeSetup, MissingRightsWarningNamesRightsAndRemedies) {
  RealtimeReport r;
  EXPECT_EQ(missing_rights_warning(r), "");
  r.missing = kMissingRtPrio | kMissingMemlock;
  const std::string w = missing_rights_warning(r);
  for (const char* needle :
       {"SCHED_FIFO", "CAP_SYS_NICE", "RLIMIT_RTPRIO", "ulimit -r", "mlockall", "RLIMIT_MEMLOCK",
        "LimitRTPRIO", "LimitMEMLOCK", "CPUSchedulingPolicy", "setcap"}) {
    EXPECT_NE(w.find(needle), std::string::npos) << needle;
  }
  EXPECT_EQ(w.find("cpu_dma_latency"), std::string::npos);
}

}  // namespace
}  // namespace capstep::rt
