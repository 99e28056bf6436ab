#pragma once
/// The standing experiment behind `capstep sim stand` and the standing tests: the robot holds
/// its standing pose under position control through SimulatedHardware (lockstep), and the run is
/// summarised from ground truth: CoM and attitude drift after settling, contacts, falls, speed.
#include "sim/simulation.hpp"
#include "sim/stepping_pattern.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace capstep::sim {

struct StandOptions {
  double duration_s = 10.0;
  double settle_s = 1.0;  ///< drift is measured from here (initial sinking excluded)
  double control_period_s = 0.001;
  bool step_in_place = false;  ///< run the open-loop stepping pattern instead of standing still
  /// Pace the loop in real time (absolute CLOCK_MONOTONIC deadlines, SimulatedHardware in
  /// real_time mode) instead of lockstep; the real-time factor is then about 1.
  bool real_time = false;
  SteppingParams stepping;
};

struct StandSummary {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;  ///< simulated seconds per wall-clock second
  Eigen::Vector3d com_settled = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_end = Eigen::Vector3d::Zero();
  double com_drift_m = 0.0;       ///< |com_end - com_settled|
  double tilt_settled_rad = 0.0;  ///< trunk tilt after settling
  double tilt_drift_rad = 0.0;    ///< angle between settled and final trunk z axes
  double yaw_drift_rad = 0.0;     ///< heading change of the trunk x axis about world z
  double max_tilt_rad = 0.0;
  int foot_points_end = 0;
  int other_points_end = 0;
  bool fell = false;
  FallReason fall = FallReason::none;
  double fall_time_s = -1.0;
  std::uint64_t lag_events = 0;  ///< real_time mode: reads that hit their deadline mid-catch-up
};

/// Resets `sim` with its configured seed and runs the standing experiment. Allocation-free loop.
StandSummary run_stand(Simulation& sim, const StandOptions& options);

}  // namespace capstep::sim
