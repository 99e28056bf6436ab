#pragma once
/// Turns the controller's per-cycle lateral CoM state, the push and fall events into push records:
/// the mirrored phase-plane trajectory from the impact to the fall or the end of the recovery
/// window, the excess energy synchronised at the impact, and the excess energy per step around the
/// push (definitions in docs/push_experiment.md). Used by `capstep push` and `capstep run` alike.
/// Offline helper: allocates while a push is being recorded; never used inside the loop.
#include <cstdint>
#include <optional>
#include <string>

#include "sim/experiment/push_record.hpp"

namespace capstep::sim {

/// The controller's view of one cycle (support-foot frame, not mirrored).
struct LateralSample {
  double t_s = 0.0;
  double y_m = 0.0;
  double ydot_m_s = 0.0;
  int support_sign = 1;    ///< +1 right support, -1 left support
  bool exchanged = false;  ///< the support exchanged at this cycle (this sample is the new step's)
};

struct PushSegmenterOptions {
  double omega_1_s = 4.0;     ///< LIP omega
  double alpha_m = 0.04;      ///< nominal apex distance (E_nom = -omega^2 alpha^2 / 2)
  double window_s = 3.0;      ///< recovery window after the impact
  double energy_dt_s = 0.01;  ///< sampling of the energy series
  double trajectory_dt_s = 0.005;  ///< sampling of the phase-plane trajectory
  /// A completed step is calm when its excess energy is below this (J/kg); see calm_steps().
  double calm_excess_j_kg = 0.025;
  /// [m] the LIP's pivot from the sole, mirrored (controller.identified_pivot): the orbital
  /// energy is taken about it, E = ydot^2 / 2 - omega^2 (y - p)^2 / 2, E_nom with alpha - p.
  double pivot_m = 0.0;
};

class PushSegmenter {
 public:
  explicit PushSegmenter(const PushSegmenterOptions& options);

  /// Every control cycle, in time order.
  void on_cycle(const LateralSample& s);
  /// An impulse was applied at `t_s` (before the cycle with that time is fed).
  void on_push(double t_s, double impulse_n_s, double gait_phase, const std::string& controller,
               int run, int push);
  /// The robot fell at `t_s`: the push being recorded (if any) ends as a fall.
  void on_fall(double t_s);
  /// The recovery window of the push being recorded (if any) ends at `t_s` without a fall.
  void close(double t_s);
  /// Reset to standing: forget the step history (energies never span a reset).
  void on_reset();

  /// Consecutive completed steps since the last push or reset whose excess energy was below
  /// `calm_excess_j_kg`: how the push experiment tells that the robot has recovered.
  int calm_steps() const noexcept { return calm_steps_; }

  /// True while a push is being recorded.
  bool recording() const noexcept { return active_.has_value(); }
  /// The record of the last push, once its window ended or it fell; empty otherwise.
  std::optional<PushRecord> take_finished();

  static double orbital_energy(double y, double ydot, double omega) noexcept {
    return 0.5 * ydot * ydot - 0.5 * omega * omega * y * y;
  }
  double excess_energy(double y, double ydot) const noexcept;

 private:
  void close_step();
  void finish(bool fell, double t_s);

  PushSegmenterOptions o_;
  double e_nom_ = 0.0;
  // Current step: sum and count of E over its samples (since the impact for the pushed step).
  double step_sum_ = 0.0;
  std::uint64_t step_n_ = 0;
  double last_step_excess_ = -1.0;  // excess energy of the last completed step, < 0: none yet
  int calm_steps_ = 0;
  std::optional<PushRecord> active_;
  double t_push_ = 0.0, next_energy_t_ = 0.0, next_traj_t_ = 0.0;
  std::optional<PushRecord> finished_;
};

}  // namespace capstep::sim
