// `capstep latency`: wake-up latency of capstep's periodic loop, measured as cyclictest does
// (rt/latency_probe.hpp), optionally side by side with cyclictest in alternating slices.
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt/allocation_counter.hpp"
#include "rt/cyclictest.hpp"
#include "rt/duration.hpp"
#include "rt/latency_probe.hpp"
#include "rt/load_generator.hpp"
#include "rt/realtime_setup.hpp"
#include "rt/stop_signal.hpp"
#include "tools/command_registry.hpp"
#include "tools/latency_report.hpp"
#include "tools/process/cycle_replay_workload.hpp"

namespace capstep::tools {
namespace {

struct LatencyArgs {
  std::string period = "1ms";
  std::string duration = "10s";
  int priority = 0;
  int cpu = -1;
  std::string load;
  int load_threads = 1;
  std::int64_t histogram_range_us = 5000;
  std::string out = "latency-out";
  std::string json;
  bool vs_cyclictest = false;
  int slices = 0;  // 0: auto, one slice per ~0.5 s per side (at least 10)
  bool no_mlock = false;
  std::string workload = "none";  // none | cycle
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "capstep latency: error: %s\n", message.c_str());
  throw ExitCode{2};
}

void make_directory(const std::string& dir) {
  if (mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error("cannot create --out directory " + dir + ": " + std::strerror(errno));
}

std::string realtime_json(const rt::RealtimeReport& r) {
  auto b = [](bool v) { return v ? "true" : "false"; };
  return std::string("\"realtime\": {\"sched_fifo\": ") + b(r.sched_fifo) +
         ", \"memory_locked\": " + b(r.memory_locked) +
         ", \"cpu_dma_latency_held\": " + b(r.dma_latency_held) + ", \"pinned\": " + b(r.pinned) +
         ", \"malloc_tuned\": " + b(r.malloc_tuned) + "}";
}

// Compute time of the workload's cycle, when one ran.
std::string stages_json(const rt::LatencyProbe& probe, const CycleReplayWorkload* workload) {
  if (workload == nullptr) return "";
  const rt::LatencySummary c = probe.compute_histogram().summary();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "\"cycle\": {\"count\": %llu, \"min_us\": %.3f, \"mean_us\": %.3f, "
                "\"p50_us\": %.1f, \"p99_us\": %.1f, \"p99_9_us\": %.1f, \"max_us\": %.3f}",
                static_cast<unsigned long long>(c.count), c.min_us, c.mean_us, c.p50_us, c.p99_us,
                c.p99_9_us, c.max_us);
  return buf;
}

void run_latency(const LatencyArgs& a) {
  std::int64_t period_ns = 0;
  std::int64_t duration_ns = 0;
  std::vector<rt::LoadKind> load;
  try {
    period_ns = rt::parse_duration_ns(a.period, rt::kNsPerUs, "--period");
    duration_ns = rt::parse_duration_ns(a.duration, rt::kNsPerSec, "--duration");
    if (!a.load.empty()) load = rt::parse_load_kinds(a.load);
  } catch (const std::invalid_argument& e) {
    usage_error(e.what());
  }
  // Below ~10 us a wake-up costs more than the period (the loop would only spin, and a 1 ns
  // period asks for 1e9 samples a second); above 1 s it is no longer a servo loop.
  if (period_ns < 10 * rt::kNsPerUs || period_ns > rt::kNsPerSec)
    usage_error("--period must be in [10us, 1s] (got '" + a.period + "'), e.g. 1ms");
  if (duration_ns > 24 * 3600 * rt::kNsPerSec)
    usage_error("--duration must be at most 24h (got '" + a.duration + "')");
  if (duration_ns < period_ns) usage_error("--duration must be at least one --period");
  if (a.slices < 0) usage_error("--slices must be at least 1 (or 0 for automatic)");
  if (a.vs_cyclictest && period_ns % rt::kNsPerUs != 0)
    usage_error("--vs-cyclictest needs a whole number of microseconds as --period (cyclictest -i)");

  // cyclictest 2.x pins its thread to the first allowed CPU even without -a, and wake-up
  // latency differs per CPU (device interrupts are not spread evenly). Without --cpu the
  // comparison therefore pins both sides to that CPU, explicitly, so they run alike.
  int cpu = a.cpu;
  std::string cpu_note;
  if (a.vs_cyclictest && cpu < 0) {
    cpu = rt::first_allowed_cpu();
    cpu_note = " (cyclictest's default placement; both sides pinned there)";
  }
  rt::LatencyProbeOptions probe_options;
  probe_options.period_ns = period_ns;
  probe_options.realtime = rt::RealtimeOptions::full(a.priority, cpu);
  probe_options.realtime.lock_memory = !a.no_mlock;
  probe_options.histogram_range_us = a.histogram_range_us;
  std::unique_ptr<rt::LatencyProbe> probe;
  try {
    probe = std::make_unique<rt::LatencyProbe>(probe_options);
  } catch (const std::invalid_argument& e) {
    usage_error(std::string(e.what()).insert(0, "--priority/--cpu/--histogram-range: "));
  }
  // The control cycle as the measured body: set up (and its frames recorded) before the loop.
  std::unique_ptr<CycleReplayWorkload> workload;
  if (a.workload == "cycle") {
    std::printf("workload: the robot's control cycle (estimation, kinematics, capture step, "
                "learner, gait, leg IK) on recorded frames; recording...\n");
    std::fflush(stdout);
    workload = std::make_unique<CycleReplayWorkload>(CycleReplayOptions{});
    std::printf("workload: %zu frames of stepping on the spot with pushes (%llu falls while "
                "recording)\n",
                workload->frames(),
                static_cast<unsigned long long>(workload->falls_while_recording()));
    probe->set_workload(workload.get());
  } else if (a.workload != "none") {
    usage_error("--workload must be none or cycle (got '" + a.workload + "')");
  }
  make_directory(a.out);

  rt::install_stop_signal_handlers();
  // Held for the whole invocation, so both sides of a comparison run under the same C-state
  // policy (cyclictest sets the same itself).
  rt::CpuDmaLatencyRequest dma;
  dma.acquire();

  const auto total_cycles = static_cast<std::uint64_t>(duration_ns / period_ns);
  // Short slices interleave the two sides finely, so bursts of machine noise (seconds long on a
  // shared host) hit both alike; each slice still holds hundreds of cycles.
  int slices = 1;
  if (a.vs_cyclictest) {
    const auto by_time =
        static_cast<int>(std::min<std::int64_t>(duration_ns / (500 * rt::kNsPerMs), 120));
    slices = a.slices > 0 ? a.slices : std::max(10, by_time);
    slices =
        static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(slices), total_cycles));
  }
  std::printf(
      "capstep latency: period %s, %s per side%s, priority %d (%s), cpu %s%s, %d slice%s%s\n",
      rt::format_duration(period_ns).c_str(), rt::format_duration(duration_ns).c_str(),
      a.vs_cyclictest ? " (capstep and cyclictest alternating)" : "", a.priority,
      a.priority > 0 ? "SCHED_FIFO" : "SCHED_OTHER", cpu >= 0 ? std::to_string(cpu).c_str() : "any",
      cpu_note.c_str(), slices, slices > 1 ? "s each" : "",
      load.empty() ? "" : (", load " + a.load).c_str());
  std::fflush(stdout);

  std::optional<rt::LoadGenerator> load_threads;
  if (!load.empty()) load_threads.emplace(load, a.load_threads);

  rt::LatencyHistogram cyclictest_hist(a.histogram_range_us, 0);
  rt::CyclictestOptions ct;
  ct.period_us = period_ns / rt::kNsPerUs;
  ct.priority = a.priority;
  ct.cpu = cpu;
  ct.histogram_range_us = a.histogram_range_us;
  ct.lock_memory = !a.no_mlock;

  for (int i = 0; i < slices && !rt::stop_signal_received(); ++i) {
    const std::uint64_t cycles =
        total_cycles / static_cast<std::uint64_t>(slices) +
        (static_cast<std::uint64_t>(i) < total_cycles % static_cast<std::uint64_t>(slices) ? 1 : 0);
    // ABBA order: neither side always runs right after the other, so slow drifts cancel.
    const bool capstep_first = i % 2 == 0;
    for (int side = 0; side < 2; ++side) {
      if (rt::stop_signal_received()) break;
      if ((side == 0) == capstep_first) {
        probe->run_slice(cycles);
      } else if (a.vs_cyclictest) {
        ct.loops = cycles;
        rt::parse_cyclictest_output(rt::run_cyclictest(ct), cyclictest_hist);
      }
    }
  }
  if (load_threads) load_threads->stop();
  if (rt::stop_signal_received()) std::printf("stopped by signal: reporting what was measured\n");

  const rt::LatencyProbeTotals& t = probe->totals();
  std::vector<LatencySide> sides;
  sides.push_back(LatencySide{"capstep", &probe->histogram(), t.overrun_cycles, t.skipped_periods,
                              t.late_wakeups, t.loop_allocations});
  std::optional<LatencyRatios> ratios;
  if (a.vs_cyclictest) {
    // cyclictest does not count overruns; a sample >= one period is one.
    sides.push_back(LatencySide{"cyclictest", &cyclictest_hist,
                                cyclictest_hist.count_at_or_above_us(ct.period_us), 0, 0,
                                std::nullopt});
    ratios = latency_ratios(probe->histogram().summary(), cyclictest_hist.summary());
  }
  print_latency_table(sides, ratios ? &*ratios : nullptr);
  if (workload) {
    const rt::LatencySummary c = probe->compute_histogram().summary();
    std::printf(
        "cycle compute (us): min %.2f  mean %.2f  p50 %.0f  p99 %.0f  p99.9 %.0f  max %.2f  over "
        "%llu cycles, %llu steps (percentiles at 1 us resolution)\n",
        c.min_us, c.mean_us, c.p50_us, c.p99_us, c.p99_9_us, c.max_us,
        static_cast<unsigned long long>(c.count),
        static_cast<unsigned long long>(workload->steps_replayed()));
  }
  const rt::RealtimeReport& r = t.realtime;
  std::printf("real-time: %s, memory %s, cpu_dma_latency %s, allocation counting: %s\n",
              r.sched_fifo ? ("SCHED_FIFO " + std::to_string(r.priority)).c_str() : "SCHED_OTHER",
              r.memory_locked ? "locked" : "not locked", dma.held() ? "0 us" : "not held",
              rt::allocation_counting_method());

  const std::string title = "wake-up latency, period " + rt::format_duration(period_ns) +
                            ", priority " + std::to_string(a.priority) +
                            (a.vs_cyclictest ? ", capstep vs cyclictest" : "");
  write_latency_histograms(a.out, sides, title);
  std::printf(
      "wrote %s/latency_histogram.csv with latency_histogram.png, latency_tail.png and "
      "latency_outliers.csv\n",
      a.out.c_str());
  if (!a.json.empty()) {
    std::string header =
        "\"period_us\": " + std::to_string(static_cast<double>(period_ns) / 1e3) +
        ", \"duration_s\": " + std::to_string(static_cast<double>(duration_ns) / 1e9) +
        ", \"priority\": " + std::to_string(a.priority) + ", \"cpu\": " + std::to_string(cpu) +
        ", \"slices\": " + std::to_string(slices) +
        ", \"histogram_range_us\": " + std::to_string(a.histogram_range_us) + ", \"load\": \"" +
        a.load + "\",\n  " + realtime_json(r) + ",\n  \"stages\": {" + stages_json(*probe, workload.get()) + "}";
    write_latency_json(a.json, header, sides, ratios ? &*ratios : nullptr);
    std::printf("wrote %s\n", a.json.c_str());
  }
  if (t.loop_allocations != 0) {
    std::fprintf(stderr, "capstep latency: error: the measured loop allocated %llu times\n",
                 static_cast<unsigned long long>(t.loop_allocations));
    throw ExitCode{3};
  }
}

const CommandRegistration kLatency{[](CLI::App& app) {
  auto args = std::make_shared<LatencyArgs>();
  auto* cmd = app.add_subcommand(
      "latency",
      "Measure the loop's wake-up latency as cyclictest does (latency = wake - deadline)");
  cmd->add_option("--period", args->period,
                  "Loop period: 1ms, 500us, 250000ns; a plain number is in us (like cyclictest -i)")
      ->capture_default_str();
  cmd->add_option("--duration", args->duration,
                  "Measurement time per side: 30s, 2min; a plain number is in s")
      ->capture_default_str();
  cmd->add_option("--priority", args->priority, "SCHED_FIFO priority 1..99 (0 = SCHED_OTHER)")
      ->capture_default_str();
  cmd->add_option("--cpu", args->cpu, "Pin the loop to this CPU (-1 = no pinning)")
      ->capture_default_str();
  cmd->add_option("--load", args->load,
                  "Background load beside the loop: busy, alloc, memory (comma separated)");
  cmd->add_option("--load-threads", args->load_threads, "Threads per load kind")
      ->capture_default_str();
  cmd->add_option("--histogram-range", args->histogram_range_us,
                  "Histogram range in us (1 us bins; beyond it samples are kept as outliers)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Directory for the histogram CSV and PNG")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write a JSON summary to this file");
  cmd->add_flag("--vs-cyclictest", args->vs_cyclictest,
                "Also run Debian's cyclictest with the same settings, in alternating slices");
  cmd->add_option("--slices", args->slices,
                  "Slices per side with --vs-cyclictest (0 = one per ~0.5 s, at least 10)")
      ->capture_default_str();
  cmd->add_flag("--no-mlock", args->no_mlock, "Do not lock memory (mlockall, cyclictest -m)");
  cmd->add_option("--workload", args->workload,
                  "Measured body: none (empty, as cyclictest) or cycle (the robot's control "
                  "cycle on recorded sensor frames; its compute time is reported)")
      ->capture_default_str();
  cmd->callback([args] { run_latency(*args); });
}};

}  // namespace
}  // namespace capstep::tools
