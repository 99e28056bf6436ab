// Table, JSON, CSV and plot for `capstep latency`.
#include "tools/latency_report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "tools/plot.hpp"

namespace capstep::tools {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f", v);
  return b;
}
std::string num(const std::optional<double>& v) { return v ? num(*v) : "null"; }

std::string side_json(const LatencySide& side) {
  const rt::LatencySummary s = side.histogram->summary();
  std::string j = "{";
  j += "\"samples\": " + std::to_string(s.count);
  j += ", \"min_us\": " + num(s.min_us);
  j += ", \"mean_us\": " + num(s.mean_us);
  j += ", \"p50_us\": " + num(s.p50_us);
  j += ", \"p99_us\": " + num(s.p99_us);
  j += ", \"p99_9_us\": " + num(s.p99_9_us);
  j += ", \"max_us\": " + num(s.max_us);
  j += ", \"overruns\": " + std::to_string(side.overruns);
  j += ", \"histogram_overflows\": " + std::to_string(s.overflows);
  j += ", \"percentiles_saturated\": " + std::string(s.percentiles_saturated ? "true" : "false");
  if (side.loop_allocations) {
    j += ", \"skipped_periods\": " + std::to_string(side.skipped_periods);
    j += ", \"late_wakeups\": " + std::to_string(side.late_wakeups);
    j += ", \"loop_allocations\": " + std::to_string(*side.loop_allocations);
  }
  return j + "}";
}

}  // namespace

LatencyRatios latency_ratios(const rt::LatencySummary& c, const rt::LatencySummary& o) {
  const auto ratio = [](double a, double b) -> std::optional<double> {
    if (b <= 0.0) return std::nullopt;
    return a / b;
  };
  return LatencyRatios{ratio(c.p99_us, o.p99_us), ratio(c.p99_9_us, o.p99_9_us),
                       ratio(c.max_us, o.max_us)};
}

void print_latency_table(const std::vector<LatencySide>& sides, const LatencyRatios* ratios) {
  std::printf("%-12s %9s %8s %8s %8s %8s %9s %9s %9s\n", "", "samples", "min_us", "mean_us",
              "p50_us", "p99_us", "p99.9_us", "max_us", "overruns");
  for (const LatencySide& side : sides) {
    const rt::LatencySummary s = side.histogram->summary();
    std::printf("%-12s %9llu %8.1f %8.1f %8.0f %8.0f %9.0f %9.1f %9llu%s\n", side.name.c_str(),
                static_cast<unsigned long long>(s.count), s.min_us, s.mean_us, s.p50_us, s.p99_us,
                s.p99_9_us, s.max_us, static_cast<unsigned long long>(side.overruns),
                s.percentiles_saturated ? "  (percentile beyond --histogram-range)" : "");
  }
  if (ratios != nullptr) {
    const auto r = [](const std::optional<double>& v) { return v ? *v : std::nan(""); };
    std::printf("%-12s %9s %8s %8s %8s %8.2f %9.2f %9.2f\n", "ratio", "", "", "", "",
                r(ratios->p99), r(ratios->p99_9), r(ratios->max));
  }
  for (const LatencySide& side : sides) {
    if (side.loop_allocations) {
      std::printf(
          "%s: %llu late wake-ups (> period/10), %llu skipped periods, %llu heap "
          "allocations in the loop\n",
          side.name.c_str(), static_cast<unsigned long long>(side.late_wakeups),
          static_cast<unsigned long long>(side.skipped_periods),
          static_cast<unsigned long long>(*side.loop_allocations));
    }
  }
}

void write_latency_json(const std::string& path, const std::string& header_json,
                        const std::vector<LatencySide>& sides, const LatencyRatios* ratios) {
  std::string j = "{\n  " + header_json;
  for (const LatencySide& side : sides) j += ",\n  \"" + side.name + "\": " + side_json(side);
  if (ratios != nullptr) {
    j += ",\n  \"ratio\": {\"p99\": " + num(ratios->p99) + ", \"p99_9\": " + num(ratios->p99_9) +
         ", \"max\": " + num(ratios->max) + "}";
  }
  j += "\n}\n";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const bool ok = std::fputs(j.c_str(), f) >= 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("error writing " + path);
}

void write_latency_histograms(const std::string& dir, const std::vector<LatencySide>& sides,
                              const std::string& title) {
  // Rows up to the highest occupied bin (plus one), so the CSV and plot stay readable.
  std::int64_t last = 1;
  for (const LatencySide& side : sides)
    for (std::int64_t us = 0; us < side.histogram->range_us(); ++us)
      if (side.histogram->bin(us) != 0) last = std::max(last, us + 1);
  CsvTable table;
  table.header.push_back("latency_us");
  table.columns.emplace_back();
  for (std::int64_t us = 0; us <= last; ++us) table.columns[0].push_back(static_cast<double>(us));
  PlotSpec plot;
  plot.title = title;
  plot.xlabel = "wake-up latency [us] (1 us bins)";
  plot.ylabel = "samples";
  plot.log_y = true;
  plot.yrange = "[0.8:*]";  // single-sample bins stay visible on the log axis
  const std::string csv = dir + "/latency_histogram.csv";
  for (const LatencySide& side : sides) {
    table.header.push_back(side.name + "_count");
    table.columns.emplace_back();
    for (std::int64_t us = 0; us <= last; ++us)
      table.columns.back().push_back(
          us < side.histogram->range_us() ? static_cast<double>(side.histogram->bin(us)) : 0.0);
    plot.series.push_back(
        PlotSeries{csv, 1, static_cast<int>(table.columns.size()), side.name, "steps lw 2"});
  }
  // Tail view: fraction of samples at or above each latency (log y), where p99/p99.9 read off
  // directly as the 1e-2 / 1e-3 crossings.
  PlotSpec tail = plot;
  tail.ylabel = "fraction of samples >= latency";
  tail.yrange = "[1e-5:1]";
  tail.series.clear();
  for (const LatencySide& side : sides) {
    table.header.push_back(side.name + "_fraction_at_or_above");
    // One pass from the top: samples >= us = overflows + bins [us, range).
    const rt::LatencyHistogram& h = *side.histogram;
    std::vector<double> at_or_above(static_cast<std::size_t>(last) + 1, 0.0);
    auto running = static_cast<double>(h.overflows());
    for (std::int64_t us = h.range_us() - 1; us >= 0; --us) {
      running += static_cast<double>(h.bin(us));
      if (us <= last) at_or_above[static_cast<std::size_t>(us)] = running;
    }
    const double total = running;
    for (double& v : at_or_above) v = total > 0 ? v / total : 0.0;
    table.columns.push_back(std::move(at_or_above));
    tail.series.push_back(
        PlotSeries{csv, 1, static_cast<int>(table.columns.size()), side.name, "steps lw 2"});
  }
  write_csv(csv, table);

  CsvTable outliers;
  outliers.header = {"side", "cycle", "latency_us"};
  outliers.columns.resize(3);
  for (std::size_t i = 0; i < sides.size(); ++i) {
    for (const rt::LatencyOutlier& o : sides[i].histogram->outliers()) {
      outliers.columns[0].push_back(static_cast<double>(i));
      outliers.columns[1].push_back(static_cast<double>(o.cycle));
      outliers.columns[2].push_back(static_cast<double>(o.value_ns) / 1000.0);
    }
  }
  write_csv(dir + "/latency_outliers.csv", outliers);
  render_png(plot, dir + "/latency_histogram.png");
  render_png(tail, dir + "/latency_tail.png");
}

}  // namespace capstep::tools
