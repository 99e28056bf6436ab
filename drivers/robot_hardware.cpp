#include "drivers/robot_hardware.hpp"

#include <stdexcept>

#include "rt/clock.hpp"

namespace capstep::drivers {

void RobotHardware::configure() {
  bus_.configure();
  if (imu_ != nullptr) imu_->configure();
}

void RobotHardware::activate() {
  const std::int64_t deadline = rt::monotonic_now_ns() + 100 * rt::kNsPerMs;
  SensorFrame frame;
  bus_.read(deadline);
  bus_.fill(frame);
  ActuatorCommand hold;
  hold.joint_count = frame.joint_count;
  hold.q_goal_rad = frame.q_rad;
  hold.stiffness.fill(1.0);
  hold.torque_enable = true;
  if (!bus_.write(hold, rt::monotonic_now_ns() + 100 * rt::kNsPerMs))
    throw std::runtime_error("robot hardware: could not enable torque (bus write failed)");
}

void RobotHardware::deactivate() noexcept {
  ActuatorCommand off;
  off.joint_count = last_.joint_count;
  off.q_goal_rad = last_.q_rad;
  off.stiffness.fill(1.0);
  off.torque_enable = false;
  bus_.write(off, rt::monotonic_now_ns() + 100 * rt::kNsPerMs);
}

bool RobotHardware::read(SensorFrame& frame, std::int64_t deadline_ns) noexcept {
  frame.stamp_ns = rt::monotonic_now_ns();
  bool any = bus_.read(deadline_ns);
  bus_.fill(frame);
  if (imu_ != nullptr) {
    any = imu_->poll() || any;
    imu_->fill(frame.imu);
  }
  last_.joint_count = frame.joint_count;
  last_.q_rad = frame.q_rad;
  return any;
}

bool RobotHardware::write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept {
  return bus_.write(command, deadline_ns);
}

}  // namespace capstep::drivers
