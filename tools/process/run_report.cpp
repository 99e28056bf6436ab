#include "tools/process/run_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "sim/experiment/push_report.hpp"
#include "tools/plot.hpp"

namespace capstep::tools {
namespace {

namespace fs = std::filesystem;

std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void write_histogram(const fs::path& csv, const rt::LatencyHistogram& h) {
  CsvTable t;
  t.header = {"bin_us", "count"};
  t.columns.resize(2);
  std::int64_t last = 0;
  for (std::int64_t us = 0; us < h.range_us(); ++us)
    if (h.bin(us) > 0) last = us;
  for (std::int64_t us = 0; us <= last; ++us) {
    t.columns[0].push_back(static_cast<double>(us));
    t.columns[1].push_back(static_cast<double>(h.bin(us)));
  }
  write_csv(csv.string(), t);
}

}  // namespace

void write_run_plots(const fs::path& out, const RunSeries& series,
                     const rt::LatencyHistogram& latency, const rt::LatencyHistogram& compute,
                     bool png) {
  {
    CsvTable t;
    t.header = {"t_s", "com_y_in_support_m", "com_ydot_in_support_m_s"};
    t.columns = {series.t_s, series.y_m, series.ydot_m_s};
    write_csv((out / "com_lateral.csv").string(), t);
    CsvTable e;
    e.header = {"t_s", "impulse_n_s", "fell", "impulse_div_50"};
    e.columns.resize(4);
    for (std::size_t i = 0; i < series.push_t_s.size(); ++i) {
      e.columns[0].push_back(series.push_t_s[i]);
      e.columns[1].push_back(series.push_n_s[i]);
      e.columns[2].push_back(0.0);
      e.columns[3].push_back(series.push_n_s[i] / 50.0);
    }
    for (double tf : series.fall_t_s) {
      e.columns[0].push_back(tf);
      e.columns[1].push_back(0.0);
      e.columns[2].push_back(1.0);
      e.columns[3].push_back(0.0);
    }
    write_csv((out / "events.csv").string(), e);
    write_histogram(out / "latency_histogram.csv", latency);
    write_histogram(out / "compute_histogram.csv", compute);
  }
  if (png) {
    PlotSpec com;
    com.title = "Lateral CoM in the support-foot frame";
    com.xlabel = "time (s)";
    com.ylabel = "y (m), ydot (m/s)";
    com.width = 1400;
    com.series = {{(out / "com_lateral.csv").string(), 1, 2, "y", "lines"},
                  {(out / "com_lateral.csv").string(), 1, 3, "ydot", "lines"}};
    if (!series.push_t_s.empty())
      com.series.push_back(
          {(out / "events.csv").string(), 1, 4, "push impulse / 50 (N s)", "impulses lw 3"});
    render_png(com, (out / "com_lateral.png").string());
    PlotSpec lat;
    lat.title = "Loop wake-up latency (1 us bins)";
    lat.xlabel = "latency (us)";
    lat.ylabel = "cycles";
    lat.log_y = true;
    lat.series = {{(out / "latency_histogram.csv").string(), 1, 2, "wake-up latency", "steps"},
                  {(out / "compute_histogram.csv").string(), 1, 2, "cycle compute time",
                   "steps"}};
    render_png(lat, (out / "latency_histogram.png").string());
  }
}

void write_run_report(const fs::path& out, const RobotProcessSummary& s, const RunSeries& series,
                      const rt::LatencyHistogram& latency, const rt::LatencyHistogram& compute,
                      const std::vector<sim::PushRecord>& pushes,
                      const control::BalanceConfig& balance, bool png) {
  write_run_plots(out, series, latency, compute, png);
  if (!pushes.empty()) {
    sim::PushReportOptions o;
    o.omega_1_s = balance.controller.omega;
    o.alpha_m = balance.controller.alpha;
    o.delta_m = balance.controller.delta;
    o.render_png = png;
    o.learning_window = 10;
    sim::write_push_report(out / "pushes", pushes, o);
  }
  std::ofstream js(out / "summary.json");
  js << "{\n"
     << "  \"duration_s\": " << json_num(s.duration_s) << ",\n"
     << "  \"cycles\": " << s.cycles << ",\n"
     << "  \"controller\": \"" << control::to_string(balance.mode) << "\",\n"
     << "  \"steps\": " << s.steps << ",\n"
     << "  \"pushes\": " << s.pushes << ",\n"
     << "  \"falls\": " << s.falls << ",\n"
     << "  \"falls_seen_early\": " << s.falls_seen_early << ",\n"
     << "  \"mean_fall_warning_s\": " << json_num(s.mean_fall_warning_s) << ",\n"
     << "  \"getup_attempts\": " << s.getup_attempts << ",\n"
     << "  \"getups\": " << s.getups << ",\n"
     << "  \"mean_getup_s\": " << json_num(s.mean_getup_s) << ",\n"
     << "  \"resets\": " << s.resets << ",\n"
     << "  \"thermal_holds\": " << s.thermal_holds << ",\n"
     << "  \"max_servo_temperature_c\": " << s.max_servo_temperature_c << ",\n"
     << "  \"step_efficiency\": " << json_num(s.efficiency_pushes ? s.step_efficiency : std::nan(""))
     << ",\n"
     << "  \"step_efficiency_ci\": [" << json_num(s.step_efficiency_ci_lo) << ", "
     << json_num(s.step_efficiency_ci_hi) << "],\n"
     << "  \"step_efficiency_pushes\": " << s.efficiency_pushes << ",\n"
     << "  \"step_efficiency_source\": \""
     << (s.efficiency_on_ground_truth ? "ground_truth" : "estimate") << "\",\n"
     << "  \"latency_us\": {\"p50\": " << json_num(s.latency_p50_us)
     << ", \"p99\": " << json_num(s.latency_p99_us) << ", \"max\": " << json_num(s.latency_max_us)
     << "},\n"
     << "  \"compute_us\": {\"p50\": " << json_num(s.compute_p50_us)
     << ", \"p99\": " << json_num(s.compute_p99_us)
     << ", \"p99_9\": " << json_num(s.compute_p99_9_us)
     << ", \"max\": " << json_num(s.compute_max_us) << "},\n"
     << "  \"late_wakeups\": " << s.late_wakeups << ",\n"
     << "  \"overrun_cycles\": " << s.overruns << ",\n"
     << "  \"skipped_periods\": " << s.skipped_periods << ",\n"
     << "  \"loop_allocations_after_warmup\": " << s.allocations_after_warmup << ",\n"
     << "  \"log_records\": " << s.log_records << ",\n"
     << "  \"log_dropped\": " << s.log_dropped << ",\n"
     << "  \"telemetry_samples_dropped\": " << s.samples_dropped << ",\n"
     << "  \"mcap_messages\": " << s.mcap_messages << ",\n"
     << "  \"mcap_bytes\": " << s.mcap_bytes << ",\n"
     << "  \"localization\": " << localization_json(s.localization) << ",\n"
     << "  \"viz\": {\"port\": " << s.viz_port << ", \"clients\": " << s.viz_clients
     << ", \"messages\": " << s.viz_messages << ", \"bytes\": " << s.viz_bytes
     << ", \"dropped\": " << s.viz_dropped << ", \"feed_dropped\": " << s.viz_feed_dropped
     << "},\n"
     << "  \"realtime_rights\": " << (s.realtime_ok ? "true" : "false") << "\n}\n";
}

}  // namespace capstep::tools
