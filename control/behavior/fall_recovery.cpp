#include "control/behavior/fall_recovery.hpp"

#include <algorithm>

namespace capstep::control {
namespace {

MotionPlayer::Pose goals_of(const ActuatorCommand &out) noexcept {
  MotionPlayer::Pose q{};
  for (std::size_t j = 0; j < out.joint_count && j < kMaxJoints; ++j)
    q[j] = out.q_goal_rad[j];
  return q;
}

} // namespace

void FallRecovery::reset() noexcept {
  reset_fall_monitor(monitor_);
  stage_ = Stage::watching;
  since_fall_s_ = 0.0;
  settled_s_ = 0.0;
}

FallRecoveryEvent FallRecovery::give_up() noexcept {
  stage_ = Stage::watching;
  return FallRecoveryEvent::gave_up;
}

FallRecoveryEvent
FallRecovery::update(const Eigen::Matrix3d &R_world_trunk,
                     const Eigen::Vector3d &omega_trunk_in_trunk, double dt_s,
                     ActuatorCommand &out) noexcept {
  update_fall_monitor(config_, monitor_, R_world_trunk, omega_trunk_in_trunk,
                      dt_s);
  FallRecoveryEvent event = FallRecoveryEvent::none;
  if (stage_ == Stage::watching) {
    if (monitor_.phase != FallPhase::falling || motions_.protect == nullptr)
      return event;
    MotionPlayer::Pose stiffness{};
    for (std::size_t j = 0; j < out.joint_count && j < kMaxJoints; ++j)
      stiffness[j] = out.stiffness[j];
    player_.start(*motions_.protect, goals_of(out), stiffness);
    stage_ = Stage::protecting;
    since_fall_s_ = 0.0;
    event = FallRecoveryEvent::falling;
  }
  since_fall_s_ += dt_s;
  if (stage_ == Stage::protecting) {
    player_.step(dt_s, out);
    for (std::size_t j = 0; j < out.joint_count && j < kMaxJoints; ++j)
      out.stiffness[j] = std::min(out.stiffness[j], config_.protect_stiffness);
    out.use_goal_current = false;
    if (is_lying(monitor_.phase)) {
      const Motion *getup =
          monitor_.phase == FallPhase::lying_prone    ? motions_.getup_prone
          : monitor_.phase == FallPhase::lying_supine ? motions_.getup_supine
                                                      : nullptr;
      if (getup == nullptr)
        return give_up();
      side_ = monitor_.phase;
      MotionPlayer::Pose stiff{};
      for (std::size_t j = 0; j < out.joint_count && j < kMaxJoints; ++j)
        stiff[j] = 1.0;
      player_.start(*getup, goals_of(out), stiff);
      stage_ = Stage::getting_up;
      settled_s_ = 0.0;
      return FallRecoveryEvent::getting_up;
    }
    const bool can_get_up =
        motions_.getup_prone != nullptr || motions_.getup_supine != nullptr;
    if (since_fall_s_ >
        (can_get_up ? motions_.lying_timeout_s : config_.protect_timeout_s))
      return give_up();
    return event;
  }
  // Getting up.
  const bool playing = player_.step(dt_s, out);
  out.use_goal_current = false;
  if (playing)
    return event;
  settled_s_ += dt_s;
  if (settled_s_ < motions_.settle_s)
    return event;
  stage_ = Stage::watching;
  if (monitor_.tilt_rad < config_.early_tilt_rad) {
    reset_fall_monitor(monitor_);
    return FallRecoveryEvent::got_up;
  }
  return FallRecoveryEvent::getup_failed;
}

} // namespace capstep::control
