#pragma once
/// What `capstep run` leaves behind: summary.json, the lateral CoM over time with the pushes and
/// falls marked, the loop's wake-up latency and compute-time histograms, and (when the robot was
/// pushed) the push experiment's figures for this run. Each plot is a PNG with its CSV.
#include <filesystem>
#include <vector>

#include "control/balance/balance_config.hpp"
#include "rt/latency_histogram.hpp"
#include "sim/experiment/push_record.hpp"
#include "tools/process/robot_process.hpp"

namespace capstep::tools {

/// Down-sampled time series of the run (100 Hz) and the push/fall events.
struct RunSeries {
  const std::vector<double>& t_s;
  const std::vector<double>& y_m;
  const std::vector<double>& ydot_m_s;
  const std::vector<double>& push_t_s;
  const std::vector<double>& push_n_s;
  const std::vector<double>& fall_t_s;
};

/// The lateral CoM and latency plots with their CSVs (com_lateral, events, latency_histogram,
/// compute_histogram); PNGs only with `png`. Also what `capstep log plot` redraws from run.mcap.
void write_run_plots(const std::filesystem::path& out, const RunSeries& series,
                     const rt::LatencyHistogram& latency, const rt::LatencyHistogram& compute,
                     bool png);

/// summary.json, the plots (write_run_plots) and, with pushes, the push experiment's figures.
void write_run_report(const std::filesystem::path& out, const RobotProcessSummary& summary,
                      const RunSeries& series, const rt::LatencyHistogram& latency,
                      const rt::LatencyHistogram& compute,
                      const std::vector<sim::PushRecord>& pushes,
                      const control::BalanceConfig& balance, bool png);

}  // namespace capstep::tools
