#include "drivers/robot_hardware.hpp"

#include <poll.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <string>
#include <stdexcept>
#include <utility>

#include "rt/clock.hpp"

namespace capstep::drivers {

RobotHardware::RobotHardware(std::vector<dxl::BusMaster*> buses, can::ImuCan* imu)
    : buses_(std::move(buses)), imu_(imu) {
  if (buses_.empty()) throw std::invalid_argument("robot hardware: no servo bus");
  if (buses_.size() > kMaxBuses)
    throw std::invalid_argument("robot hardware: " + std::to_string(buses_.size()) +
                                " servo buses, at most " + std::to_string(kMaxBuses));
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

bool RobotHardware::read_buses(std::int64_t deadline_ns) noexcept {
  if (buses_.size() == 1) {
    const bool any = buses_[0]->read(deadline_ns);
    wait_lateness_ns_ = buses_[0]->read_wait_lateness_ns();
    return any;
  }
  // Every bus's instruction goes out first; the replies of all buses then come in together.
  for (auto* b : buses_) b->begin_read(deadline_ns);
  wait_lateness_ns_ = 0;
  std::array<pollfd, kMaxBuses> fds{};
  std::array<std::size_t, kMaxBuses> bus_of{};
  std::uint32_t failed = 0;  // buses whose port reported an error: no more waiting for them
  for (;;) {
    const std::int64_t now = rt::monotonic_now_ns();
    std::size_t waiting = 0;
    std::int64_t wake = deadline_ns;
    for (std::size_t k = 0; k < buses_.size(); ++k) {
      dxl::BusMaster& b = *buses_[k];
      if (b.read_complete() || now >= b.read_until_ns() || (failed >> k & 1U) != 0) continue;
      fds[waiting] = pollfd{b.fd(), POLLIN, 0};
      bus_of[waiting] = k;
      wake = std::min(wake, b.read_until_ns());
      ++waiting;
    }
    if (waiting == 0 || now >= wake) break;
    const timespec ts = rt::to_timespec(wake - now);
    const int r = ppoll(fds.data(), waiting, &ts, nullptr);
    if (r == 0) {  // slept to `wake`: how late the scheduler woke us
      wait_lateness_ns_ = std::max(wait_lateness_ns_, rt::monotonic_now_ns() - wake);
      continue;
    }
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t i = 0; i < waiting; ++i) {
      if (fds[i].revents == 0) continue;
      if (!buses_[bus_of[i]]->take_read() && (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) != 0)
        failed |= 1U << bus_of[i];
    }
  }
  bool any = false;
  for (auto* b : buses_) {
    any = b->end_read(deadline_ns) || any;
    wait_lateness_ns_ = std::max(wait_lateness_ns_, b->read_wait_lateness_ns());
  }
  return any;
}

bool RobotHardware::read(SensorFrame& frame, std::int64_t deadline_ns) noexcept {
  frame.stamp_ns = rt::monotonic_now_ns();
  bool any = read_buses(deadline_ns);
  for (auto* b : buses_) b->fill(frame);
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

std::int64_t RobotHardware::read_wait_lateness_ns() const noexcept { return wait_lateness_ns_; }

}  // namespace capstep::drivers
