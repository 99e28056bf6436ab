// The end-of-run summary `capstep run` prints (the same figures as summary.json, run_report.cpp).
#include <cstdio>

#include "tools/process/localization_report.hpp"
#include "tools/process/robot_process.hpp"
#include "tools/process/viz_stream.hpp"

namespace capstep::tools {

void print_summary(const RobotProcessSummary& s, const std::string& hw_name) {
  std::printf("\ncapstep run summary (%s)\n", hw_name.c_str());
  std::printf("  duration            %.1f s, %llu cycles\n", s.duration_s,
              static_cast<unsigned long long>(s.cycles));
  std::printf("  steps               %d\n", s.steps);
  std::printf("  pushes              %d\n", s.pushes);
  std::printf("  falls               %d\n", s.falls);
  if (s.falls_seen_early > 0)
    std::printf("  falls seen early    %d (protective pose %.3f s before the reset or get-up, "
                "mean)\n",
                s.falls_seen_early, s.mean_fall_warning_s);
  if (s.getup_attempts > 0 || s.resets > 0)
    std::printf("  get-ups             %d of %d attempts stood the robot up (mean %.2f s); %d "
                "reset(s) to standing\n",
                s.getups, s.getup_attempts, s.mean_getup_s, s.resets);
  std::printf("  servo temperature   max %.0f C, %d thermal stop(s) (config/robot.yaml `thermal`)\n",
              s.max_servo_temperature_c, s.thermal_holds);
  const char* source = s.efficiency_on_ground_truth ? "ground truth" : "estimate";
  if (s.efficiency_pushes > 0)
    std::printf(
        "  step efficiency     %.1f %% (95 %% interval %.1f .. %.1f %%, %d pushes; on the %s)\n",
        100 * s.step_efficiency, 100 * s.step_efficiency_ci_lo,
        100 * s.step_efficiency_ci_hi, s.efficiency_pushes, source);
  else
    std::printf("  step efficiency     n/a (no recovered push; on the %s)\n", source);
  std::printf("  loop latency        p50 %.1f us, p99 %.1f us, max %.1f us\n", s.latency_p50_us,
              s.latency_p99_us, s.latency_max_us);
  std::printf("  cycle compute       p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n",
              s.compute_p50_us, s.compute_p99_us, s.compute_p99_9_us, s.compute_max_us);
  std::printf("  late wake-ups       %llu, overrun cycles %llu, skipped periods %llu\n",
              static_cast<unsigned long long>(s.late_wakeups),
              static_cast<unsigned long long>(s.overruns),
              static_cast<unsigned long long>(s.skipped_periods));
  std::printf("  overruns by cause   I/O %llu (read past its deadline %llu, write %llu); host %llu "
              "(loop woke after the read deadline %llu, a read wait woke late %llu); compute "
              "%llu\n",
              static_cast<unsigned long long>(s.overruns_io_read + s.overruns_io_write),
              static_cast<unsigned long long>(s.overruns_io_read),
              static_cast<unsigned long long>(s.overruns_io_write),
              static_cast<unsigned long long>(s.overruns_late_wakeup + s.overruns_read_woke_late),
              static_cast<unsigned long long>(s.overruns_late_wakeup),
              static_cast<unsigned long long>(s.overruns_read_woke_late),
              static_cast<unsigned long long>(s.overruns_compute));
  std::printf("  read budget         ends %.0f us before the cycle deadline: compute + write "
              "p99.9 %.0f us, read return past its deadline p99.9 %.0f us (worst in an overrun "
              "%.0f us)\n",
              s.read_reserve_us, s.after_read_p99_9_us, s.read_overshoot_p99_9_us,
              s.max_read_overshoot_us);
  print_localization_summary(s.localization);
  std::printf("  loop allocations    %llu after warm-up\n",
              static_cast<unsigned long long>(s.allocations_after_warmup));
  std::printf("  log records         %llu written, %llu dropped\n",
              static_cast<unsigned long long>(s.log_records),
              static_cast<unsigned long long>(s.log_dropped));
  if (!s.mcap_path.empty())
    std::printf("  MCAP log            %s: %llu messages, %.1f MB (%.0f kB/s of run); %llu "
                "telemetry samples dropped\n",
                s.mcap_path.c_str(), static_cast<unsigned long long>(s.mcap_messages),
                static_cast<double>(s.mcap_bytes) * 1e-6,
                s.duration_s > 0.0 ? static_cast<double>(s.mcap_bytes) * 1e-3 / s.duration_s : 0.0,
                static_cast<unsigned long long>(s.samples_dropped));
  print_viz_summary(s);
  std::printf("  real-time rights    %s\n", s.realtime_ok ? "SCHED_FIFO + mlockall" : "missing "
                                                          "(ran without; see the warning above)");
}

}  // namespace capstep::tools
