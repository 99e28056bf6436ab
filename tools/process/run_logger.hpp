#pragma once
/// The robot process's logger thread side (tools/process/robot_process): drains
/// the loop's log ring into run_log.csv, run.mcap (with the telemetry samples'
/// ring), the push segmenter (the step efficiency) and the plots' series,
/// within fixed memory bounds over hours.
/// Lowest priority; allocates and writes files (not the loop).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/balance/balance_config.hpp"
#include "rt/spsc_ring.hpp"
#include "sim/experiment/push_record.hpp"
#include "sim/experiment/push_segmenter.hpp"
#include "tools/process/decimating_series.hpp"
#include "tools/process/loop_channels.hpp"
#include "tools/telemetry/live_params.hpp"
#include "tools/telemetry/run_mcap.hpp"
#include "tools/telemetry/viz_server.hpp"

namespace capstep::tools {

/// The logger's memory bounds (flat over hours): plot rows of the lateral
/// state, and the newest pushes that keep their trajectories and energy series
/// (~17 kB each: 3 s at 200 Hz and 100 Hz). At 100 Hz, 10000 rows are 100 s at
/// full resolution; a 1 h run plots at 0.4-0.7 s. 30 pushes are the last ~2
/// minutes of demo pushes. Together about 0.8 MB.
constexpr std::size_t kPlotRows = 10000;
constexpr std::size_t kPushesWithTrajectories = 30;

/// Drains the log ring into run_log.csv and the push segmenter (lowest
/// priority), and with `mcap` the log and sample rings into run.mcap. The
/// segmenter reads the ground truth when the run has it (the embedded
/// simulation), as the push experiment does, else the controller's estimate.
class RunLogger {
public:
  RunLogger(rt::SpscRing<LogRecord> &log, const std::filesystem::path &csv,
            const control::BalanceConfig &bc, bool ground_truth,
            rt::SpscRing<telemetry::TelemetrySample> *samples = nullptr,
            telemetry::RunMcap *mcap = nullptr,
            rt::SpscRing<telemetry::ParamChange> *param_changes = nullptr)
      : log_(log), samples_(samples), mcap_(mcap), param_changes_(param_changes),
        file_(std::fopen(csv.c_str(), "w")),
        segmenter_(
            {bc.controller.omega, bc.controller.alpha, 3.0, 0.01, 0.005, 0.025,
             bc.controller.identified_pivot}),
        mode_(control::to_string(bc.mode)), ground_truth_(ground_truth) {
    if (!file_)
      throw std::runtime_error(csv.string() + ": cannot create the run log");
    std::fprintf(file_, "cycle,t_s,y_m,ydot_m_s,com_z_m,roll_rad,pitch_rad,"
                        "support_sign,phase,T_s,"
                        "F_model_m,step_size_m,correction_m,apex_error_m,case,"
                        "flags,steps,push_n_s,"
                        "latency_us,compute_us,true_y_m,true_ydot_m_s\n");
  }
  ~RunLogger() {
    if (file_)
      std::fclose(file_);
  }
  RunLogger(const RunLogger &) = delete;
  RunLogger &operator=(const RunLogger &) = delete;

  /// Writes everything queued; returns the number of records written. The
  /// samples go into run.mcap in cycle order among the records.
  std::size_t drain() {
    std::size_t n = 0;
    LogRecord r;
    while (log_.try_pop(r)) {
      write_samples(r.cycle.cycle);
      write(r);
      ++n;
    }
    write_samples(~std::uint64_t{0});
    records_ += n;
    return n;
  }
  /// Hands copies of the records and samples to the live stream too (null: none).
  void set_viz(telemetry::VizServer *viz) noexcept { viz_ = viz; }
  std::uint64_t records() const noexcept { return records_; }
  /// Support exchanges in the logged records of the whole run (across falls and
  /// restarts).
  std::uint64_t steps() const noexcept { return steps_; }
  std::vector<sim::PushRecord> &pushes() { return finished_; }
  /// The plots' lateral state (t, y, ydot) at 100 Hz, decimated past kPlotRows.
  const DecimatingSeries<3> &lateral() const noexcept { return lateral_; }
  std::vector<double> push_t, push_j, fall_t;

private:
  void write(const LogRecord &e);
  void write_samples(std::uint64_t up_to_cycle);
  void write_param_changes(double t_s);

  rt::SpscRing<LogRecord> &log_;
  rt::SpscRing<telemetry::TelemetrySample> *samples_;
  telemetry::RunMcap *mcap_;
  telemetry::VizServer *viz_ = nullptr;
  rt::SpscRing<telemetry::ParamChange> *param_changes_;
  std::FILE *file_;
  sim::PushSegmenter segmenter_;
  std::string mode_;
  bool ground_truth_;
  int push_index_ = 0;
  bool prev_exchanged_ = false;
  std::uint64_t records_ = 0;
  std::uint64_t steps_ = 0;
  std::vector<sim::PushRecord> finished_;
  DecimatingSeries<3> lateral_{kPlotRows};
};

} // namespace capstep::tools
