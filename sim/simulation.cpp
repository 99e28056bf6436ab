#include "sim/simulation.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace capstep::sim {
namespace {

constexpr double kVelocityLsb = 0.229 * 2.0 * std::numbers::pi / 60.0;  // rad/s, addr 128
constexpr double kCurrentLsbMx = 3.36e-3;                               // A, addr 126 (MX 2.0)
constexpr double kVoltageLsb = 0.1;                                     // V, addr 144

double quantize(double v, double lsb) { return std::round(v / lsb) * lsb; }

RobotDescription with_servo_options(RobotDescription robot, const ServoConfig& servo) {
  if (!servo.reflected_inertia) {
    for (HingeSpec& h : robot.joints) h.servo.reflected_inertia_kg_m2 = 0.0;
  }
  return robot;
}

}  // namespace

Simulation::Simulation(const RobotDescription& robot, const SimConfig& config)
    : config_(config),
      world_(with_servo_options(robot, config.servo), config.physics, config.contact),
      imu_(config.imu, config.magnetometer, config.physics.gravity_m_s2, config.noise) {
  config_.validate();
  const std::size_t n = world_.joint_count();
  if (n > kMaxJoints) {
    throw std::invalid_argument("sim: the robot has " + std::to_string(n) + " joints, at most " +
                                std::to_string(kMaxJoints) + " are supported");
  }
  std::vector<PidGainsTicks> gains(n, config_.servo.gains);
  for (const auto& [model, g] : config_.servo.model_gains) {
    bool used = false;
    for (std::size_t j = 0; j < n; ++j) {
      if (robot.joints[j].servo.model == model) {
        gains[j] = g;
        used = true;
      }
    }
    if (!used) {
      throw std::invalid_argument("sim config: servo.model_gains." + model +
                                  ": no joint of the robot uses that servo model");
    }
  }
  for (const auto& [name, g] : config_.servo.joint_gains) {
    const int j = robot.find_joint(name);
    if (j < 0) {
      throw std::invalid_argument("sim config: servo.joint_gains." + name +
                                  ": no joint of that name in the robot model");
    }
    gains[static_cast<std::size_t>(j)] = g;
  }
  for (std::size_t j = 0; j < n; ++j) {
    servo_params_.push_back(make_servo_params(robot.joints[j].servo, config_.servo, gains[j]));
  }
  nominal_v_ = n > 0 ? robot.joints[0].servo.supply_voltage_v : 12.0;
  servo_states_.resize(n);
  drives_.resize(n);
  standing_q_ = robot.standing_q_rad.empty() ? std::vector<double>(n, 0.0) : robot.standing_q_rad;
  reset(config_.seed);
}

void Simulation::restart_servos(const double* q_hold_rad) noexcept {
  ActuatorCommand hold{};
  hold.joint_count = static_cast<std::uint32_t>(servo_states_.size());
  for (std::size_t j = 0; j < servo_states_.size(); ++j) {
    servo_states_[j] = initial_servo_state(servo_params_[j]);
    drives_[j] = ServoDrive{};
    hold.q_goal_rad[j] = q_hold_rad[j];
    hold.stiffness[j] = 1.0;
  }
  hold.torque_enable = true;
  active_ = hold;
  pending_ = hold;
  has_pending_ = false;
  supply_v_ = nominal_v_;
  push_until_s_ = -1.0;
  imu_vel_before_.setZero();
  imu_acc_.setZero();
  fall_ = FallReason::none;
}

void Simulation::reset_to_standing() {
  world_.place_on_ground(standing_q_.data());
  restart_servos(standing_q_.data());
  trunk_height_standing_m_ = world_.link_pose(0).translation().z();
}

void Simulation::place_lying(Lying side, const double* q_rad, double yaw_rad, double roll_rad) {
  // Prone: the trunk pitched +90 deg about its y axis (its forward x axis points down).
  const double pitch = side == Lying::prone ? 0.5 * std::numbers::pi : -0.5 * std::numbers::pi;
  const Eigen::Matrix3d R_world_root =
      (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  world_.place_on_ground(q_rad, R_world_root);
  restart_servos(q_rad);
}

void Simulation::reset(std::uint64_t seed) {
  // QuickStep reorders constraints with ODE's dRandInt: on this world's own stream.
  world_.seed_random(seed);
  imu_.reset(seed);
  reset_to_standing();
  world_.reset_time();
}

void Simulation::set_command(const ActuatorCommand& cmd) noexcept {
  if (config_.servo.command_delay_cycles == 0) {
    active_ = cmd;
    return;
  }
  if (has_pending_) active_ = pending_;
  pending_ = cmd;
  has_pending_ = true;
}

void Simulation::step() noexcept {
  const double h = world_.step_s();
  const std::size_t n = world_.joint_count();
  const bool enabled = active_.torque_enable;
  const bool implicit = config_.physics.actuation == Actuation::implicit_motor;
  const std::size_t commanded = std::min<std::size_t>(active_.joint_count, n);
  for (std::size_t j = 0; j < n; ++j) {
    const double q_meas = ticks_to_angle(angle_to_ticks(world_.last_joint_angle(j)));
    const bool on = enabled && j < commanded;
    // Max/Min Position Limit (addr 48/52): the firmware clamps the goal into the joint's range.
    const HingeSpec& hinge = world_.robot().joints[j];
    const double goal = j < commanded
                            ? std::clamp(active_.q_goal_rad[j], hinge.lower_rad, hinge.upper_rad)
                            : q_meas;
    const double stiffness = j < commanded ? active_.stiffness[j] : 0.0;
    drives_[j] = servo_drive(servo_params_[j], servo_states_[j], goal, q_meas, stiffness, on,
                             supply_v_, h, implicit);
    if (on && active_.use_goal_current) {
      // Current-based position mode (Operating Mode 5): Goal Current (addr 102, per servo) caps
      // the current, and with it the torque, of every servo of the joint.
      const double cap = servo_params_[j].torque_constant_nm_a *
                         std::max(0.0, active_.goal_current_a[j]) *
                         static_cast<double>(hinge.servo.parallel_count);
      drives_[j].torque_max_nm = std::min(drives_[j].torque_max_nm, cap);
    }
    if (implicit) {
      world_.set_motor(j, drives_[j].v_star_rad_s, drives_[j].torque_max_nm,
                       world_.motor_cfm_for_damping(drives_[j].damping_nm_s_rad));
    } else {  // the hinge motor stays off (FMax 0, ODE's default)
      world_.add_torque(j, servo_torque(drives_[j], world_.last_joint_rate(j)));
    }
  }
  if (push_until_s_ > world_.time_s() + 0.5 * h) {
    for (std::size_t b = 0; b < world_.body_count(); ++b) {
      world_.add_force_at_com(b, push_force_ * (world_.body_mass(b) / world_.total_mass()));
    }
  }
  const auto imu_body = static_cast<std::size_t>(world_.robot().imu_body);
  const Eigen::Vector3d imu_point = world_.robot().X_imu_link_imu.translation();
  imu_vel_before_ = world_.point_velocity(imu_body, imu_point);
  world_.step();
  imu_acc_ = (world_.point_velocity(imu_body, imu_point) - imu_vel_before_) / h;

  double total_current = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    // What the motor applied: the same law at the solved speed (explicit: at the old speed).
    const double tau = servo_torque(drives_[j], world_.last_joint_rate(j));
    servo_after_step(servo_params_[j], servo_states_[j], tau, supply_v_, h);
    total_current += std::abs(servo_states_[j].current_a);
  }
  supply_v_ = nominal_v_ - config_.servo.supply_resistance_ohm * total_current;
  imu_.update(world_.time_s(), imu_truth());
  check_fall();
}

void Simulation::advance(double duration_s) noexcept {
  const auto steps = static_cast<long>(std::llround(duration_s / world_.step_s()));
  for (long i = 0; i < steps; ++i) step();
}

ImuTruth Simulation::imu_truth() const noexcept {
  const auto b = static_cast<std::size_t>(world_.robot().imu_body);
  ImuTruth t;
  t.R_world_imu = world_.link_pose(b).linear() * world_.robot().X_imu_link_imu.linear();
  t.omega_in_world = world_.body_angular_velocity(b);
  t.acc_in_world = imu_acc_;
  return t;
}

void Simulation::check_fall() noexcept {
  if (fall_ != FallReason::none) return;
  const double c = std::clamp(world_.link_pose(0).linear()(2, 2), -1.0, 1.0);
  if (std::acos(c) > config_.fall.tilt_threshold_rad) {
    fall_ = FallReason::tilt;
  } else if (config_.fall.non_foot_contact_is_fall && world_.contacts().other_points > 0) {
    fall_ = FallReason::non_foot_contact;
  } else if (world_.link_pose(0).translation().z() <
             config_.fall.min_height_fraction * trunk_height_standing_m_) {
    fall_ = FallReason::sank;
  }
}

const char* to_string(FallReason r) noexcept {
  switch (r) {
    case FallReason::none:
      return "none";
    case FallReason::tilt:
      return "trunk tilt";
    case FallReason::non_foot_contact:
      return "non-foot contact";
    case FallReason::sank:
      return "trunk sank below half its standing height";
  }
  return "?";
}

void Simulation::read_sensors(SensorFrame& f) const noexcept {
  const std::size_t n = world_.joint_count();
  f.stamp_ns = std::llround(world_.time_s() * 1e9);
  f.joint_count = static_cast<std::uint32_t>(n);
  const double v = quantize(supply_v_, kVoltageLsb);
  for (std::size_t j = 0; j < n; ++j) {
    const ServoState& s = servo_states_[j];
    f.q_rad[j] = ticks_to_angle(angle_to_ticks(world_.last_joint_angle(j)));
    f.dq_rad_s[j] = quantize(world_.last_joint_rate(j), kVelocityLsb);
    f.current_a[j] = quantize(s.current_a, kCurrentLsbMx);
    f.voltage_v[j] = v;
    f.temperature_c[j] = std::round(s.temperature_c);
    f.hardware_error_bits[j] = s.error_bits;
    f.status[j] = s.error_bits != 0 ? JointStatus::hardware_error : JointStatus::ok;
    f.age_cycles[j] = 0;
  }
  const ImuReading& r = imu_.latest();
  for (int i = 0; i < 3; ++i) {
    f.imu.gyro_in_imu_rad_s[static_cast<std::size_t>(i)] = r.gyro_in_imu_rad_s(i);
    f.imu.acc_in_imu_m_s2[static_cast<std::size_t>(i)] = r.acc_in_imu_m_s2(i);
    f.imu.mag_in_imu[static_cast<std::size_t>(i)] = r.mag_in_imu_au(i);
  }
  f.imu.temperature_c = config_.servo.ambient_temperature_c;
  f.imu.sample_time_ns = std::llround(r.sample_time_s * 1e9);
  f.imu.valid = r.sample_count > 0;
}

void Simulation::push_impulse(const Eigen::Vector3d& J) noexcept {
  const Eigen::Vector3d dv = J / world_.total_mass();
  for (std::size_t b = 0; b < world_.body_count(); ++b) world_.add_velocity(b, dv);
}

void Simulation::push_force(const Eigen::Vector3d& F, double duration_s) noexcept {
  push_force_ = F;
  push_until_s_ = world_.time_s() + duration_s;
}

GroundTruth Simulation::ground_truth() const noexcept {
  GroundTruth g;
  g.time_s = world_.time_s();
  g.com_in_world = world_.com();
  g.linear_momentum = world_.linear_momentum();
  g.com_vel_in_world = g.linear_momentum / world_.total_mass();
  g.X_world_trunk = world_.link_pose(0);
  g.trunk_omega_in_world = world_.body_angular_velocity(0);
  g.trunk_tilt_rad = std::acos(std::clamp(g.X_world_trunk.linear()(2, 2), -1.0, 1.0));
  g.imu = imu_truth();
  g.contacts = world_.contacts();
  g.fall = fall_;
  return g;
}

}  // namespace capstep::sim
