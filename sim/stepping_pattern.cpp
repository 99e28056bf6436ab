#include "sim/stepping_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace capstep::sim {

SteppingInPlace::SteppingInPlace(const RobotDescription& robot, const SteppingParams& params)
    : p_(params), joint_count_(static_cast<std::uint32_t>(robot.joints.size())) {
  auto find = [&](const std::string& name) {
    const int j = robot.find_joint(name);
    if (j < 0)
      throw std::invalid_argument("stepping pattern: the robot has no joint '" + name + "'");
    return j;
  };
  const char* sides[2] = {"left_", "right_"};
  for (std::size_t s = 0; s < 2; ++s) {
    const std::string side = sides[s];
    legs_[s] = Leg{find(side + "hip_roll"), find(side + "hip_pitch"), find(side + "knee"),
                   find(side + "ankle_pitch"), find(side + "ankle_roll")};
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
