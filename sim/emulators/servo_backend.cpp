#include "sim/emulators/servo_backend.hpp"

namespace capstep::sim {

double SimpleServoBackend::present_position_rad(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).position_rad;
}
double SimpleServoBackend::present_velocity_rad_s(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).velocity_rad_s;
}
double SimpleServoBackend::present_current_a(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).current_a;
}
double SimpleServoBackend::present_voltage_v(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).voltage_v;
}
double SimpleServoBackend::present_temperature_c(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).temperature_c;
}
void SimpleServoBackend::set_goal_position_rad(std::size_t i, double goal_rad) {
  std::lock_guard lock(mutex_);
  auto& s = servos_.at(i);
  s.goal_rad = goal_rad;
  if (s.torque) s.position_rad = goal_rad;
}
void SimpleServoBackend::set_torque_enable(std::size_t i, bool enabled) {
  std::lock_guard lock(mutex_);
  auto& s = servos_.at(i);
  s.torque = enabled;
  if (enabled) s.position_rad = s.goal_rad;
}
void SimpleServoBackend::set_position(std::size_t i, double rad) {
  std::lock_guard lock(mutex_);
  servos_.at(i).position_rad = rad;
}
void SimpleServoBackend::set_velocity(std::size_t i, double rad_s) {
  std::lock_guard lock(mutex_);
  servos_.at(i).velocity_rad_s = rad_s;
}
void SimpleServoBackend::set_current(std::size_t i, double a) {
  std::lock_guard lock(mutex_);
  servos_.at(i).current_a = a;
}
void SimpleServoBackend::set_temperature(std::size_t i, double c) {
  std::lock_guard lock(mutex_);
  servos_.at(i).temperature_c = c;
}
double SimpleServoBackend::goal(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).goal_rad;
}
bool SimpleServoBackend::torque(std::size_t i) {
  std::lock_guard lock(mutex_);
  return servos_.at(i).torque;
}

}  // namespace capstep::sim
