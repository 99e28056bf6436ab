// `capstep log`: what a run's MCAP log (run.mcap, docs/telemetry.md) holds, as a summary, as one
// CSV per channel, or as the run's plots drawn again.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "rt/latency_histogram.hpp"
#include "tools/command_registry.hpp"
#include "tools/process/decimating_series.hpp"
#include "tools/process/run_logger.hpp"
#include "tools/process/run_report.hpp"
#include "tools/telemetry/log_export.hpp"
#include "tools/telemetry/mcap_reader.hpp"

namespace {

using namespace capstep;
using json = nlohmann::json;

struct LogArgs {
  std::string file;
  std::string out;
  bool json = false;
  bool png = true;
};

void run_summary(const LogArgs& a) {
  const telemetry::McapReader reader(a.file);
  telemetry::LogSummary s = telemetry::summarize_log(reader);
  s.file = a.file;
  const std::string text = a.json ? telemetry::summary_json(s) : telemetry::summary_text(s);
  std::fputs(text.c_str(), stdout);
}

void run_csv(const LogArgs& a) {
  const telemetry::McapReader reader(a.file);
  const auto files = telemetry::export_csv(reader, a.out);
  for (const auto& f : files) std::printf("%s\n", f.c_str());
}

double number_or(const json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

/// The series `capstep run` plots, read back from the log: the lateral CoM, the pushes and falls,
/// the wake-up latency and compute time.
void run_plot(const LogArgs& a) {
  const telemetry::McapReader reader(a.file);
  tools::DecimatingSeries<3> lateral(tools::kPlotRows);
  std::vector<double> push_t, push_j, fall_t;
  rt::LatencyHistogram latency(1000, 1024), compute(10000, 256);
  std::uint64_t cycles = 0;
  reader.scan([&](const telemetry::McapChannel& c, const telemetry::McapMessage& m) {
    if (c.topic != "/cycle" && c.topic != "/pushes" && c.topic != "/falls") return;
    const json j = json::parse(m.data);
    const double t = number_or(j, "t_s", 0.0);
    if (c.topic == "/cycle") {
      // As the run keeps it: the cycles whose index is a multiple of 10 (100 Hz at 1 kHz).
      if (j.value("cycle", std::uint64_t{1}) % 10 == 0)
        lateral.push({t, number_or(j, "com_y_in_support_m", 0.0),
                      number_or(j, "com_ydot_in_support_m_s", 0.0)});
      latency.record(std::llround(number_or(j, "latency_us", 0.0) * 1e3), cycles);
      compute.record(std::llround(number_or(j, "compute_us", 0.0) * 1e3), cycles);
      ++cycles;
    } else if (c.topic == "/pushes") {
      push_t.push_back(t);
      push_j.push_back(number_or(j, "impulse_n_s", 0.0));
    } else {
      fall_t.push_back(t);
    }
  });
  if (cycles == 0) {
    std::fprintf(stderr,
                 "capstep log plot: %s has no /cycle messages: not a capstep run "
                 "log\n",
                 a.file.c_str());
    throw tools::ExitCode{1};
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  const tools::RunSeries series{
      lateral.column(0), lateral.column(1), lateral.column(2), push_t, push_j, fall_t};
  tools::write_run_plots(a.out, series, latency, compute, a.png);
  std::printf(
      "%s: com_lateral, events, latency_histogram, compute_histogram (%llu cycles, %zu "
      "pushes, %zu falls)\n",
      a.out.c_str(), static_cast<unsigned long long>(cycles), push_t.size(), fall_t.size());
}

const tools::CommandRegistration kLog{[](CLI::App& app) {
  auto* log = app.add_subcommand("log", "Read a run's MCAP log (run.mcap): summary, CSV, plots");
  log->require_subcommand(1);
  auto* summary = log->add_subcommand(
      "summary", "Channels, schemas, message counts and time span (every record read and checked)");
  auto sa = std::make_shared<LogArgs>();
  summary->add_option("file", sa->file, "The MCAP file")->required()->check(CLI::ExistingFile);
  summary->add_flag("--json", sa->json, "Print the summary as JSON");
  summary->callback([sa] { run_summary(*sa); });

  auto* csv = log->add_subcommand("csv", "One CSV per channel, the JSON messages flattened");
  auto ca = std::make_shared<LogArgs>();
  csv->add_option("file", ca->file, "The MCAP file")->required()->check(CLI::ExistingFile);
  csv->add_option("--out,-o", ca->out, "Output folder (created)")->required();
  csv->callback([ca] { run_csv(*ca); });

  auto* plot = log->add_subcommand("plot", "Draw the run's plots again from its log");
  auto pa = std::make_shared<LogArgs>();
  plot->add_option("file", pa->file, "The MCAP file")->required()->check(CLI::ExistingFile);
  plot->add_option("--out,-o", pa->out, "Output folder (created)")->required();
  plot->add_flag("!--no-png", pa->png, "Only the CSVs and gnuplot scripts");
  plot->callback([pa] { run_plot(*pa); });
}};

}  // namespace
