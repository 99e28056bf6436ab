#include "tools/process/lifecycle.hpp"

namespace capstep::tools {

void Lifecycle::start_ramp(double t_s, const std::array<double, kMaxJoints>& from,
                           const std::array<double, kMaxJoints>& to) noexcept {
  ramp_.plan(from, to, config_.dof, config_.limits);
  ramp_t0_s_ = t_s;
}

void Lifecycle::hold_ramp(double t_s, ActuatorCommand& command) noexcept {
  ramp_.sample(t_s - ramp_t0_s_, command.q_goal_rad);
  command.torque_enable = true;
}

void Lifecycle::apply(double t_s, const SensorFrame& frame, control::RobotCycle& cycle,
                      ActuatorCommand& command) noexcept {
  if (torque_off_.load(std::memory_order_relaxed) && state_ != RobotState::torque_off &&
      state_ != RobotState::done) {
    state_ = RobotState::torque_off;
    off_cycles_ = 0;
  }
  const bool shutdown = shutdown_.load(std::memory_order_relaxed);
  switch (state_) {
    case RobotState::standing_up:
      if (!started_) {  // from where the robot is: goals were set to it before torque went on
        started_ = true;
        start_ramp(t_s, frame.q_rad, config_.standing_q_rad);
        last_goal_ = frame.q_rad;
      }
      if (shutdown) {  // not up yet: sit down from where the move has got to
        start_ramp(t_s, last_goal_, config_.crouch_q_rad);
        state_ = RobotState::sitting_down;
      } else if (ramp_.finished(t_s - ramp_t0_s_)) {
        state_ = RobotState::running;  // the controller's standing command is the pose reached
        break;
      }
      hold_ramp(t_s, command);
      break;
    case RobotState::running:
      if (!shutdown) break;
      state_ = cycle.walking() ? RobotState::finishing_step : RobotState::standing;
      stand_until_s_ = t_s + config_.stand_s;
      break;
    case RobotState::finishing_step:
      // The exchange is the one moment both feet are down; stopping then stands where they are.
      if (!cycle.walking() || (cycle.record().flags & control::kCycleExchanged) != 0) {
        cycle.set_walking(false);
        state_ = RobotState::standing;
        stand_until_s_ = t_s + config_.stand_s;
      }
      break;
    case RobotState::standing:
      if (cycle.walking()) cycle.set_walking(false);  // a late walk command does not restart it
      if (t_s < stand_until_s_) break;
      start_ramp(t_s, command.q_goal_rad, config_.crouch_q_rad);
      state_ = RobotState::sitting_down;
      hold_ramp(t_s, command);
      break;
    case RobotState::sitting_down:
      hold_ramp(t_s, command);
      if (ramp_.finished(t_s - ramp_t0_s_)) {
        state_ = RobotState::torque_off;
        off_cycles_ = 0;
      }
      break;
    case RobotState::torque_off:
    case RobotState::done:
      command.q_goal_rad = last_goal_;
      command.torque_enable = false;
      command.use_goal_current = false;
      if (state_ == RobotState::torque_off && ++off_cycles_ >= config_.torque_off_cycles)
        state_ = RobotState::done;
      return;  // last_goal_ stays the pose torque went off at
    default:
      break;
  }
  last_goal_ = command.q_goal_rad;
}

}  // namespace capstep::tools
