#include "drivers/robot_hardware.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "rt/clock.hpp"

namespace capstep::drivers {

RobotHardware::RobotHardware(std::vector<dxl::BusMaster*> buses, can::ImuCan* imu)
    : buses_(std::move(buses)), imu_(imu) {
  if (buses_.empty()) throw std::invalid_argument("robot hardware: no servo bus");
  for (const auto* b : buses_)
    if (b == nullptr) throw std::invalid_argument("robot hardware: a servo bus is null");
}

void RobotHardware::configure() {
  for (auto* b : buses_) b->configure();
  if (imu_ != nullptr) imu_->configure();
}

void RobotHardware::activate() {
  const std::int64_t deadline = rt::monotonic_now_ns() + 100 * rt::kNsPerMs;
  SensorFrame frame;
  for (auto* b : buses_) {
    b->read(deadline);
    b->fill(frame);
  }
  ActuatorCommand hold;
  hold.joint_count = frame.joint_count;
  hold.q_goal_rad = frame.q_rad;
  hold.stiffness.fill(1.0);
  hold.torque_enable = true;
  for (auto* b : buses_)
    if (!b->write(hold, rt::monotonic_now_ns() + 100 * rt::kNsPerMs))
      throw std::runtime_error("robot hardware: could not enable torque (bus write failed)");
  last_.joint_count = frame.joint_count;
  last_.q_rad = frame.q_rad;
}

void RobotHardware::deactivate() noexcept {
  ActuatorCommand off;
  off.joint_count = last_.joint_count;
  off.q_goal_rad = last_.q_rad;
  off.stiffness.fill(1.0);
  off.torque_enable = false;
  for (auto* b : buses_) b->write(off, rt::monotonic_now_ns() + 100 * rt::kNsPerMs);
}

bool RobotHardware::read(SensorFrame& frame, std::int64_t deadline_ns) noexcept {
  frame.stamp_ns = rt::monotonic_now_ns();
  bool any = false;
  const std::size_t n = buses_.size();
  for (std::size_t k = 0; k < n; ++k) {
    // An equal share of what is left for this bus and the ones after it.
    const std::int64_t now = rt::monotonic_now_ns();
    const std::int64_t share = std::max<std::int64_t>(0, deadline_ns - now) /
                               static_cast<std::int64_t>(n - k);
    any = buses_[k]->read(k + 1 == n ? deadline_ns : now + share) || any;
    buses_[k]->fill(frame);
  }
  if (imu_ != nullptr) {
    any = imu_->poll() || any;
    imu_->fill(frame.imu);
  }
  last_.joint_count = frame.joint_count;
  last_.q_rad = frame.q_rad;
  return any;
}

bool RobotHardware::write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept {
  bool ok = true;
  for (auto* b : buses_) ok = b->write(command, deadline_ns) && ok;
  return ok;
}

std::int64_t RobotHardware::read_wait_lateness_ns() const noexcept {
  std::int64_t worst = 0;
  for (const auto* b : buses_) worst = std::max(worst, b->read_wait_lateness_ns());
  return worst;
}

}  // namespace capstep::drivers
