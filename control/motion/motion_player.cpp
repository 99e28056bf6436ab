#include "control/motion/motion_player.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

void MotionPlayer::start(const Motion& motion, const Pose& q_start_rad,
                         const Pose& stiffness_start) noexcept {
  motion_ = &motion;
  q_ = q_start_rad;
  stiffness_ = stiffness_start;
  index_ = 0;
  elapsed_s_ = 0.0;
  playing_ = !motion.keyframes.empty();
  if (playing_) begin_keyframe();
}

void MotionPlayer::begin_keyframe() noexcept {
  const Keyframe& k = motion_->keyframes[index_];
  const std::size_t dof = std::min(motion_->dof, kMaxJoints);
  double T = k.duration_s;
  for (std::size_t j = 0; j < dof; ++j) {
    from_[j] = q_[j];
    const double d = k.sets_q[j] ? k.q_rad[j] - q_[j] : 0.0;
    sign_[j] = d < 0.0 ? -1.0 : 1.0;
    T = std::max(T, fastest_time(std::abs(d), motion_->max_velocity_rad_s[j],
                                 motion_->max_acceleration_rad_s2[j]));
    if (k.sets_stiffness[j]) stiffness_[j] = k.stiffness[j];
  }
  for (std::size_t j = 0; j < dof; ++j) {
    const double d = k.sets_q[j] ? std::abs(k.q_rad[j] - from_[j]) : 0.0;
    profile_[j] =
        plan_in_time(d, T, motion_->max_velocity_rad_s[j], motion_->max_acceleration_rad_s2[j]);
  }
  move_s_ = T;
  t_s_ = 0.0;
}

bool MotionPlayer::step(double dt_s, ActuatorCommand& out) noexcept {
  if (motion_ == nullptr) return false;
  const std::size_t dof = std::min(motion_->dof, kMaxJoints);
  if (playing_) {
    elapsed_s_ += dt_s;
    t_s_ += dt_s;
    // Past the end of this keyframe (move + hold): finish it and carry the rest into the next.
    while (playing_ && t_s_ >= move_s_ + motion_->keyframes[index_].hold_s) {
      const double rest = t_s_ - move_s_ - motion_->keyframes[index_].hold_s;
      const Keyframe& k = motion_->keyframes[index_];
      for (std::size_t j = 0; j < dof; ++j)
        if (k.sets_q[j]) q_[j] = k.q_rad[j];
      if (++index_ >= motion_->keyframes.size()) {
        playing_ = false;
        break;
      }
      begin_keyframe();
      t_s_ = rest;
    }
    if (playing_) {
      for (std::size_t j = 0; j < dof; ++j) q_[j] = from_[j] + sign_[j] * profile_[j].path(t_s_);
    }
  }
  out.joint_count = static_cast<std::uint32_t>(dof);
  for (std::size_t j = 0; j < dof; ++j) {
    out.q_goal_rad[j] = q_[j];
    out.stiffness[j] = stiffness_[j];
  }
  out.torque_enable = true;
  return playing_;
}

}  // namespace capstep::control
