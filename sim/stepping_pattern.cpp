#include "sim/stepping_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace capstep::sim {

SteppingInPlace::SteppingInPlace(const RobotDescription& robot, const SteppingParams& params)
    : p_(params), joint_count_(static_cast<std::uint32_t>(robot.joints.size())) {
  for (std::size_t s = 0; s < 2; ++s) {
    const auto& leg = robot.leg_joints[s];
    for (const int j : leg) {
      if (j < 0 || static_cast<std::size_t>(j) >= robot.joints.size())
        throw std::invalid_argument(
            "stepping pattern: the robot description has no legs (describe_robot() of a model "
            "with two soles sets them)");
    }
    // Chain order: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll.
    legs_[s] = Leg{leg[1], leg[2], leg[3], leg[4], leg[5]};
  }
  for (std::size_t j = 0; j < robot.joints.size() && j < kMaxJoints; ++j) {
    standing_[j] = robot.standing_q_rad.empty() ? 0.0 : robot.standing_q_rad[j];
  }
}

void SteppingInPlace::command(double t_s, ActuatorCommand& cmd) const noexcept {
  cmd.joint_count = joint_count_;
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < joint_count_; ++j) {
    cmd.q_goal_rad[j] = standing_[j];
    cmd.stiffness[j] = 1.0;
  }
  const double ramp = std::clamp(t_s / p_.ramp_s, 0.0, 1.0);
  const double s = std::sin(2.0 * std::numbers::pi * p_.frequency_hz * t_s);
  // Both legs roll the same way: the trunk translates sideways over one foot.
  const double roll = ramp * p_.roll_amplitude_rad * s;
  for (std::size_t leg = 0; leg < 2; ++leg) {
    const Leg& L = legs_[leg];
    cmd.q_goal_rad[static_cast<std::size_t>(L.hip_roll)] += roll;
    cmd.q_goal_rad[static_cast<std::size_t>(L.ankle_roll)] -= roll;
    // Positive roll moves the trunk towards -y (over the right foot): lift the left leg then.
    // Lift only while the sway is near its peak, so the CoM is over the stance foot.
    const double side = leg == 0 ? s : -s;
    const double lift = ramp * p_.knee_lift_rad * std::max(0.0, (side - 0.4) / 0.6);
    cmd.q_goal_rad[static_cast<std::size_t>(L.knee)] += lift;
    cmd.q_goal_rad[static_cast<std::size_t>(L.hip_pitch)] -= 0.5 * lift;
    cmd.q_goal_rad[static_cast<std::size_t>(L.ankle_pitch)] -= 0.5 * lift;
  }
}

}  // namespace capstep::sim
