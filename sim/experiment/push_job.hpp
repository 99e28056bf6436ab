#pragma once
/// One job of the push experiment: one controller's sequence of pushes on the simulated robot in
/// lockstep, following the paper's protocol (docs/push_experiment.md): stand, step on the spot,
/// push at a random gait phase with J ~ U[-J_max, J_max], let it recover, push again; after a
/// fall reset to standing and walk again. The robot runs the same RobotCycle as `capstep run`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/experiment/push_campaign.hpp"
#include "sim/experiment/push_record.hpp"

namespace capstep::sim {

struct PushProtocol {
  double max_impulse_n_s = 9.0;  ///< pushes are uniform in [-max, max]
  double stand_s = 0.5;          ///< standing after a (re)set before stepping starts
  double settle_s = 3.0;         ///< undisturbed stepping before the first push after a reset
  /// Recovery window after each push (recorded): recovery_s, then stepping on until the robot has
  /// recovered (the last `recovered_steps` steps each with an excess energy below
  /// `recovered_excess_j_kg`) or the window reaches `max_window_s`, then on until the gait
  /// reaches a phase drawn uniformly from [0, 1) (at most the gait's slowest step), where the
  /// next push comes. A fall anywhere in it is this push's.
  /// A max_window_s below recovery_s means no wait beyond recovery_s. A window in which the
  /// servo temperature guard stops the walk ends unrecovered.
  double recovery_s = 3.0;
  int recovered_steps = 2;
  /// J/kg; the undisturbed open-loop gait's steps stay below it (p99 0.023 J/kg, 300 steps).
  double recovered_excess_j_kg = 0.025;
  double max_window_s = 12.0;
};

/// Files the job reads (the same the robot process reads).
struct PushJobFiles {
  std::string urdf, robot_config, sim_config, balance_config;
  std::string actuation_config;  ///< empty: neutral actuation (every joint stiff, no feed-forward)
};

/// Summary numbers of a finished job (the records carry the rest).
struct PushJobStats {
  int pushes = 0, falls = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double omega_1_s = 0.0, alpha_m = 0.0, delta_m = 0.0;  ///< the controller's LIP parameters
};

/// Runs the job; `progress(n)` is called after each push with the number done.
/// Throws std::runtime_error (config and model errors) before the first push.
std::vector<PushRecord> run_push_job(const PushJobSpec& spec, const PushJobFiles& files,
                                     const PushProtocol& protocol,
                                     const std::function<void(std::uint64_t)>& progress,
                                     PushJobStats* stats = nullptr);

}  // namespace capstep::sim
