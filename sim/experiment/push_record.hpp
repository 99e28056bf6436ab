#pragma once
/// What the push experiment records about one push, and how it is stored on disk.
///
/// All lateral states are in the support-foot frame and mirrored to right support (y -> l*y,
/// ydot -> l*ydot with l = +1 right support, -1 left), so both legs share one phase plane
/// (paper, "Experimental Setup"). Energies are the lateral LIP orbital energy per unit mass,
/// E = ydot^2/2 - omega^2 y^2/2, and "excess energy" is e = |E - E_nom| with
/// E_nom = -omega^2 alpha^2 / 2, the energy of the nominal orbit (docs/push_experiment.md).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace capstep::sim {

/// One sample of the mirrored lateral CoM state, `t_s` after the impact.
struct PhaseSample {
  double t_s = 0.0;
  double y_m = 0.0;
  double ydot_m_s = 0.0;
};

/// Everything kept about one push.
struct PushRecord {
  std::string controller;      ///< open_loop, timing, timing_step, timing_step_learning
  std::int32_t run = 0;        ///< repetition index within a campaign (one seed per run)
  std::int32_t push = 0;       ///< push index within the run, from 0
  double impulse_n_s = 0.0;    ///< signed lateral impulse (+y = towards the robot's left)
  double gait_phase = 0.0;     ///< gait phase in [0, 1) at the impact
  bool fell = false;
  double time_to_fall_s = 0.0; ///< impact to fall detection; 0 when it did not fall
  /// Impact to the next push (or the fall): the recovery window's length.
  double window_s = 0.0;
  /// The robot was back on its undisturbed orbit when the window ended (never after a fall).
  bool recovered = false;
  /// Excess energy of the steps around the push: [0] the step before the impact, [1] the pushed
  /// step (samples after the impact only), [2] the capture step, [3...] the steps after it.
  std::vector<double> step_excess_energy;
  /// Excess energy sampled every `energy_dt_s` from the impact on (synchronised at the impact).
  std::vector<double> excess_energy_series;
  double energy_dt_s = 0.01;
  /// Mirrored lateral state from the impact to the fall or the end of the recovery window.
  std::vector<PhaseSample> trajectory;
};

/// Index of the pushed step and of the capture step in `PushRecord::step_excess_energy`.
inline constexpr std::size_t kPrePushStep = 0;
inline constexpr std::size_t kPushedStep = 1;
inline constexpr std::size_t kCaptureStep = 2;

/// Writes records as three CSV files in `dir` (pushes.csv, steps.csv, series.csv plus
/// trajectories.csv), via temporary files renamed into place so a crash never leaves half a shard.
/// Throws std::runtime_error naming the file on an I/O error.
void write_push_records(const std::filesystem::path& dir, const std::vector<PushRecord>& records);

/// Reads what write_push_records wrote. Throws std::runtime_error naming the file, the line and
/// what is wrong when a file is missing or malformed.
std::vector<PushRecord> read_push_records(const std::filesystem::path& dir);

}  // namespace capstep::sim
