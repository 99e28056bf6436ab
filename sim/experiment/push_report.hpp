#pragma once
/// Writes the push experiment's outputs from its records: each figure as a CSV, the gnuplot
/// script that draws it and (when gnuplot is installed) the PNG, plus `summary.json`.
///   fall_probability.{csv,gp,png}      probability to fall vs |J|, all controllers
///   heatmap_<controller>.{csv,gp,png}  fall heat map, >=10 contour, LIP zero-energy lines
///   energy_after_impact.{csv,gp,png}   excess energy synchronised at the impact
///   energy_per_step.{csv,gp,png}       excess energy per step after the push (box plots)
///   step_efficiency.{csv,gp,png}       step efficiencies, three readings, 95 % intervals
///   learning_curve.{csv,gp,png}        capture-step efficiency over the push index
#include <filesystem>
#include <string>
#include <vector>

#include "sim/experiment/push_analysis.hpp"

namespace capstep::sim {

struct PushReportOptions {
  double omega_1_s = 0.0;  ///< LIP omega of the model, for the zero-energy lines
  double alpha_m = 0.0;    ///< nominal apex distance, reported in the summary
  double delta_m = 0.0;    ///< nominal support exchange location, reported in the summary
  double bin_n_s = 0.5;    ///< |J| bin width of the fall curve
  double max_impulse_n_s = 9.0;
  std::size_t steps_after_push = 6;  ///< steps shown in the per-step box plots
  int learning_window = 50;          ///< pushes per point of the learning curve
  bool render_png = true;            ///< run gnuplot on the scripts
};

/// One controller's step efficiencies as the report computed them (docs/push_experiment.md):
/// the capture step (1 - e_1 / e_0), the step after it (1 - e_2 / e_1) and both (1 - e_2 / e_0).
struct ControllerEfficiency {
  std::string controller;
  StepEfficiency capture, next_step, two_steps;
};

/// What the report wrote, and whether every PNG was rendered.
struct PushReportResult {
  std::vector<ControllerEfficiency> efficiencies;  ///< in canonical controller order
  std::vector<std::filesystem::path> files;
  bool png_rendered = false;
  std::string png_message;  ///< why PNGs are missing, when they are
};

/// Controllers in their canonical order (paper: increasing complexity).
const std::vector<std::string>& canonical_controllers();

/// Writes every output into `out_dir`. Throws std::runtime_error naming the file on I/O errors.
PushReportResult write_push_report(const std::filesystem::path& out_dir,
                                   const std::vector<PushRecord>& records,
                                   const PushReportOptions& options);

/// Runs `gnuplot script` in the script's folder; returns an empty string on success, else why not.
std::string run_gnuplot(const std::filesystem::path& script);

}  // namespace capstep::sim
