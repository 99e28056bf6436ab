#include "sim/hil/ode_device_world.hpp"

#include <cmath>

#include "rt/clock.hpp"
#include "rt/realtime_setup.hpp"
#include "sim/model_adapter.hpp"

namespace capstep::sim {

OdeDeviceWorld::OdeDeviceWorld(const control::RobotModel& model, const SimConfig& config)
    : description_(describe_robot(model)), sim_(description_, config) {
  sim_.reset(config.seed);
  for (std::size_t j = 0; j < model.dof(); ++j) {
    const control::ServoSpec& s = model.joint(j).servo;
    for (std::uint32_t k = 0; k < s.count; ++k) {
      EmulatedServoConfig e;
      e.id = s.ids[k];
      e.model_number = control::dynamixel_model_number(s.model);
      emulated_.push_back(e);
      dxl::ServoConfig c;
      c.id = s.ids[k];
      c.model_number = e.model_number;
      c.direction = s.direction[k];
      c.zero_offset_rad = s.zero_offset_rad[k];
      c.joint_index = static_cast<std::uint32_t>(j);
      // The driver scales the gain the simulated servo runs (config/sim.yaml), so stiffness 1
      // is the simulation's own servo and the actuation config's P gain must equal it.
      c.nominal_p_gain =
          static_cast<std::uint16_t>(std::lround(sim_.servo_params(j).kp_pwm_per_tick * 128.0));
      configs_.push_back(c);
      joint_of_servo_.push_back(static_cast<std::uint32_t>(j));
      drives_joint_.push_back(k == 0);
      torque_.push_back(false);
    }
  }
  command_.joint_count = static_cast<std::uint32_t>(model.dof());
  for (std::size_t j = 0; j < model.dof(); ++j) {
    command_.q_goal_rad[j] = model.standing_pose()[j];
    command_.stiffness[j] = 1.0;
  }
  // Until the driver enables torque, hold the standing pose so the robot does not collapse
  // while the process starts (a real robot would be held on its stand).
  command_.torque_enable = true;
  sim_.set_command(command_);
  sim_.read_sensors(frame_);
  truth_ = sim_.ground_truth();
  fall_times_s_.reserve(256);
}

OdeDeviceWorld::~OdeDeviceWorld() { stop(); }

void OdeDeviceWorld::start(int rt_priority) {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this, rt_priority] {
    // Best effort: without the right the world runs at normal priority (rt reports it).
    rt::RealtimeReport report;
    rt::apply_thread_settings(rt::RealtimeOptions{rt_priority}, report);
    run();
  });
}

void OdeDeviceWorld::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void OdeDeviceWorld::run() {
  const double h = sim_.step_s();
  const auto step_ns = static_cast<std::int64_t>(h * 1e9 + 0.5);
  std::int64_t next = rt::monotonic_now_ns();
  while (running_.load(std::memory_order_relaxed)) {
    {
      std::lock_guard lock(mutex_);
      step_command_ = command_;
    }
    sim_.set_command(step_command_);
    sim_.step();
    bool fell = false;
    const double fall_t = sim_.time_s();
    if (sim_.fall() != FallReason::none) {
      ++falls_;
      fell = true;
      sim_.reset_to_standing();
    }
    sim_.read_sensors(step_frame_);
    const GroundTruth truth = sim_.ground_truth();
    {
      std::lock_guard lock(mutex_);
      frame_ = step_frame_;
      truth_ = truth;
      if (fell && fall_times_s_.size() < fall_times_s_.capacity()) fall_times_s_.push_back(fall_t);
    }
    ++steps_;
    next += step_ns;
    const std::int64_t now = rt::monotonic_now_ns();
    if (now > next + 20 * step_ns) {  // far behind: count it and do not try to catch up
      lag_ += static_cast<std::uint64_t>((now - next) / step_ns);
      next = now;
    }
    rt::sleep_until_ns(next);
  }
}

double OdeDeviceWorld::present_position_rad(std::size_t i) {
  std::lock_guard lock(mutex_);
  const auto& c = configs_[i];
  return (frame_.q_rad[c.joint_index] - c.zero_offset_rad) * c.direction;
}
double OdeDeviceWorld::present_velocity_rad_s(std::size_t i) {
  std::lock_guard lock(mutex_);
  return frame_.dq_rad_s[configs_[i].joint_index] * configs_[i].direction;
}
double OdeDeviceWorld::present_current_a(std::size_t i) {
  std::lock_guard lock(mutex_);
  return frame_.current_a[configs_[i].joint_index] * configs_[i].direction;
}
double OdeDeviceWorld::present_voltage_v(std::size_t i) {
  std::lock_guard lock(mutex_);
  return frame_.voltage_v[configs_[i].joint_index];
}
double OdeDeviceWorld::present_temperature_c(std::size_t i) {
  std::lock_guard lock(mutex_);
  return frame_.temperature_c[configs_[i].joint_index];
}
void OdeDeviceWorld::set_goal_position_rad(std::size_t i, double goal_rad) {
  if (!drives_joint_[i]) return;
  std::lock_guard lock(mutex_);
  const auto& c = configs_[i];
  command_.q_goal_rad[c.joint_index] = goal_rad * c.direction + c.zero_offset_rad;
}
void OdeDeviceWorld::set_position_p_gain(std::size_t i, std::uint16_t p) {
  if (!drives_joint_[i] || configs_[i].nominal_p_gain == 0) return;
  std::lock_guard lock(mutex_);
  command_.stiffness[configs_[i].joint_index] =
      static_cast<double>(p) / static_cast<double>(configs_[i].nominal_p_gain);
}
void OdeDeviceWorld::hold_pose(const std::array<double, kMaxJoints>& q_rad, std::size_t dof) {
  std::lock_guard lock(mutex_);
  for (std::size_t j = 0; j < dof && j < kMaxJoints; ++j) command_.q_goal_rad[j] = q_rad[j];
}
double OdeDeviceWorld::stiffness(std::size_t joint) {
  std::lock_guard lock(mutex_);
  return command_.stiffness[joint];
}
void OdeDeviceWorld::set_torque_enable(std::size_t i, bool enabled) {
  std::lock_guard lock(mutex_);
  torque_[i] = enabled;
}

EmulatedImuSample OdeDeviceWorld::imu_sample(std::int64_t) {
  std::lock_guard lock(mutex_);
  const GroundTruth& gt = truth_;
  EmulatedImuSample t;
  const Eigen::Quaterniond q(gt.X_world_trunk.rotation());
  t.q_wxyz = {q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 3; ++k) {
    t.gyro_rad_s[k] = frame_.imu.gyro_in_imu_rad_s[k];
    t.acc_m_s2[k] = frame_.imu.acc_in_imu_m_s2[k];
    t.mag_au[k] = frame_.imu.mag_in_imu[k];
  }
  t.temperature_c = frame_.imu.temperature_c;
  return t;
}

std::vector<double> OdeDeviceWorld::fall_times_s() {
  std::lock_guard lock(mutex_);
  return fall_times_s_;
}

GroundTruth OdeDeviceWorld::ground_truth() {
  std::lock_guard lock(mutex_);
  return truth_;
}

}  // namespace capstep::sim
