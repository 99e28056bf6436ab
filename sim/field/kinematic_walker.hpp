#pragma once
/// A kinematic stand-in for the omnidirectional walk: moves a pose along random velocity
/// commands (vx, vy, omega in the robot frame, redrawn every command_interval_s, approached with
/// the configured acceleration limits, turned back into the field near its lines) and reports leg
/// odometry increments with a per-trial scale error and per-step noise. Its outputs are the types
/// the walking gait will publish (control/world/field_observations.hpp), so the localization does
/// not know which one feeds it. Deterministic for a seed; allocation-free.
#include "control/localization/filter_rng.hpp"
#include "control/world/field_model.hpp"
#include "control/world/field_observations.hpp"
#include "sim/field/perception_config.hpp"

namespace capstep::sim {

class KinematicWalker {
 public:
  KinematicWalker(const control::FieldModel& field, const WalkerParams& params,
                  std::uint64_t seed) noexcept;

  /// Puts the robot at `pose` standing still, with a new odometry scale error.
  void reset(const control::FieldPose& pose) noexcept;
  /// Moves the robot to `pose` without telling the odometry (a kidnap).
  void teleport(const control::FieldPose& pose) noexcept { pose_ = pose; }
  /// A uniformly random pose inside the field's lines.
  control::FieldPose random_pose() noexcept;

  /// Walks for `duration_s` (in steps of step_s); returns the odometry measured over it.
  control::OdometryIncrement walk(double duration_s) noexcept;

  const control::FieldPose& pose() const noexcept { return pose_; }
  control::FilterRng& rng() noexcept { return rng_; }

 private:
  void step(double dt, control::OdometryIncrement& odometry) noexcept;

  const control::FieldModel& field_;
  WalkerParams params_;
  control::FilterRng rng_;
  control::FieldPose pose_;
  double v_[3] = {0.0, 0.0, 0.0};        ///< current velocity (vx, vy, omega)
  double command_[3] = {0.0, 0.0, 0.0};  ///< commanded
  double until_next_command_s_ = 0.0;
  double odometry_scale_ = 1.0;
};

}  // namespace capstep::sim
