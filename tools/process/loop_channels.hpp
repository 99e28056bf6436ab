#pragma once
/// What travels between the robot process's loop thread and the threads below
/// it (behaviour, status, shutdown watch) through the lock-free channels of rt/
/// (tools/process/robot_process):
///   behaviour -> loop: OperatorCommand (latest-value mailbox), PushRequest
///   (SPSC ring) loop -> behaviour, status: StateSnapshot (latest-value
///   mailbox, any number of readers)
/// All trivially copyable: the loop copies them without allocating.
#include <cstdint>
#include <limits>
#include <type_traits>

#include "control/cycle/robot_cycle.hpp"
#include "tools/process/startup_state.hpp"

namespace capstep::tools {

/// Loop -> logger: one cycle's record and, on the embedded simulation, the
/// ground truth of the lateral CoM state in the frame of that cycle's support
/// sole (sim::SupportSoleTruth), read in the loop thread, where the simulation
/// is stepped. NaN without a simulation (hil, real).
struct LogRecord {
  control::CycleRecord cycle;
  double true_y_m = std::numeric_limits<double>::quiet_NaN();
  double true_ydot_m_s = std::numeric_limits<double>::quiet_NaN();
};

/// Behaviour -> loop: what the robot should do.
struct OperatorCommand {
  bool walk = false;
};

/// Behaviour -> loop: one lateral push of the demo (simulation only).
struct PushRequest {
  double impulse_n_s = 0.0;
};

/// Loop -> behaviour and status: the latest state.
struct StateSnapshot {
  control::CycleRecord record;
  std::int32_t pushes = 0, falls = 0;
  std::uint64_t log_dropped = 0;
  RobotState state =
      RobotState::running; ///< the lifecycle's (running without one)
  std::uint32_t states_seen =
      0; ///< bit s: the loop was in state s (none is missed between reads)
  /// For the localization: the attitude estimator's heading (the yaw of R_world_trunk, fused
  /// from the magnetometer; control/estimation), valid once the estimator runs with it.
  double heading_rad = 0.0;
  bool heading_valid = false;
  /// The gait's leg odometry and its epoch (a new epoch: it restarted from zero).
  control::Pose2d odometry;
  std::uint32_t odometry_epoch = 0;
  /// On the embedded simulation: the trunk's true planar pose in the simulation's world.
  bool has_truth = false;
  control::Pose2d truth_in_world;
};

static_assert(std::is_trivially_copyable_v<LogRecord>,
              "LogRecord travels through an SPSC ring");
static_assert(std::is_trivially_copyable_v<OperatorCommand>);
static_assert(std::is_trivially_copyable_v<PushRequest>);
static_assert(std::is_trivially_copyable_v<StateSnapshot>);

} // namespace capstep::tools
