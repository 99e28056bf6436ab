#include "sim/hil/recording_servo_backend.hpp"

#include "rt/clock.hpp"

namespace capstep::sim {

RecordingServoBackend::RecordingServoBackend(ServoBackend& inner, std::size_t servos)
    : inner_(inner), goal_rad_(servos, 0.0), goal_writes_(servos, 0) {
  events_.reserve(16 * servos);
}

double RecordingServoBackend::present_voltage_v(std::size_t i) {
  double v;
  {
    std::lock_guard lock(mutex_);
    v = voltage_v_;
  }
  return std::isnan(v) ? inner_.present_voltage_v(i) : v;
}

double RecordingServoBackend::present_temperature_c(std::size_t i) {
  double c;
  {
    std::lock_guard lock(mutex_);
    c = temperature_c_;
  }
  return std::isnan(c) ? inner_.present_temperature_c(i) : c;
}

void RecordingServoBackend::set_goal_position_rad(std::size_t i, double goal_rad) {
  {
    std::lock_guard lock(mutex_);
    goal_rad_[i] = goal_rad;
    ++goal_writes_[i];
    if (i == traced_ && trace_.size() < trace_.capacity())
      trace_.push_back({rt::monotonic_now_ns(), goal_rad});
  }
  inner_.set_goal_position_rad(i, goal_rad);
}

void RecordingServoBackend::set_torque_enable(std::size_t i, bool enabled) {
  {
    std::lock_guard lock(mutex_);
    events_.push_back({i, enabled, goal_rad_[i], goal_writes_[i], rt::monotonic_now_ns()});
  }
  inner_.set_torque_enable(i, enabled);
}

void RecordingServoBackend::set_voltage_override(double v) {
  std::lock_guard lock(mutex_);
  voltage_v_ = v;
}

void RecordingServoBackend::set_temperature_override(double c) {
  std::lock_guard lock(mutex_);
  temperature_c_ = c;
}

std::vector<RecordingServoBackend::TorqueEvent> RecordingServoBackend::torque_events() {
  std::lock_guard lock(mutex_);
  return events_;
}

std::uint64_t RecordingServoBackend::goal_writes(std::size_t i) {
  std::lock_guard lock(mutex_);
  return goal_writes_[i];
}

double RecordingServoBackend::last_goal_rad(std::size_t i) {
  std::lock_guard lock(mutex_);
  return goal_rad_[i];
}

void RecordingServoBackend::trace(std::size_t i, std::size_t capacity) {
  std::lock_guard lock(mutex_);
  traced_ = i;
  trace_.clear();
  trace_.reserve(capacity);
}

std::vector<RecordingServoBackend::GoalSample> RecordingServoBackend::traced_goals() {
  std::lock_guard lock(mutex_);
  return trace_;
}

}  // namespace capstep::sim
