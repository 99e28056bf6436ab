#include "control/cycle/robot_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace capstep::control {

static_assert(std::is_trivially_copyable_v<CycleRecord>);
static_assert(sizeof(CycleRecord) <= 96);

RobotCycle::RobotCycle(const RobotModel& model, const BalanceConfig& balance)
    : model_(model),
      ik_(model),
      stage_(balance, ik_, ik_.leg_joints()),
      attitude_model_(make_attitude_estimator_model(model)),
      state_(model),
      kin_(model),
      period_s_(1.0 / model.config().servo_rate_hz) {
  // The sagittal reference: where the CoM stands over the sole in the standing pose (the model's
  // CoM is not above the sole frame's origin). Computed once, with an upright trunk.
  RobotState standing(model);
  for (std::size_t j = 0; j < model.dof(); ++j) {
    standing.q[static_cast<Eigen::Index>(j)] = model.standing_pose()[j];
  }
  KinematicsData kin(model);
  forward_kinematics(model, kin, standing.q, standing.dq);
  center_of_mass_velocity(model, kin);
  SupportFrameData support;
  support.support = Foot::right;
  support.initialised = true;
  com_in_support_frame(model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), period_s_,
                       0.0, support);
  com_x_standing_ = support.com_in_support.x();
  reset();
}

void RobotCycle::reset() noexcept {
  reset_attitude(attitude_);
  support_ = SupportFrameData{};
  walking_ = false;
  start_walking_ = false;
  last_stamp_ns_ = 0;
  stage_.reset(0.0, +1);
}

void RobotCycle::set_walking(bool walking) noexcept {
  if (walking && !walking_) start_walking_ = true;
  if (!walking) {
    walking_ = false;
    start_walking_ = false;
  }
}

void RobotCycle::set_attitude(const Eigen::Matrix3d& R_world_trunk) noexcept {
  reset_attitude(attitude_, R_world_trunk);
}

const CycleRecord& RobotCycle::update(const SensorFrame& frame, ActuatorCommand& out) noexcept {
  const std::size_t dof = model_.dof();
  const double t = static_cast<double>(frame.stamp_ns) * 1e-9;
  // The measured cycle time, bounded so a stall or a clock jump cannot destabilise the filters.
  double dt = period_s_;
  if (last_stamp_ns_ != 0 && frame.stamp_ns > last_stamp_ns_)
    dt = std::clamp(static_cast<double>(frame.stamp_ns - last_stamp_ns_) * 1e-9, 0.25 * period_s_,
                    4.0 * period_s_);
  last_stamp_ns_ = frame.stamp_ns;

  std::uint16_t flags = 0;
  for (std::size_t j = 0; j < dof; ++j) {
    state_.q[static_cast<Eigen::Index>(j)] = frame.q_rad[j];
    state_.dq[static_cast<Eigen::Index>(j)] = frame.dq_rad_s[j];
    if (frame.status[j] != JointStatus::ok) flags |= kCycleJointStale;
  }
  if (frame.imu.stale) flags |= kCycleImuStale;
  update_attitude(attitude_model_, attitude_, frame.imu, dt);
  state_.R_world_trunk = attitude_.R_world_trunk;
  state_.omega_trunk_in_trunk = attitude_.omega_trunk_in_trunk;

  // Kinematics in the frame of the gait's support foot.
  forward_kinematics(model_, kin_, state_.q, state_.dq);
  center_of_mass_velocity(model_, kin_);
  const Foot foot = stage_.support_sign() > 0 ? Foot::right : Foot::left;
  support_.switched = support_.initialised && support_.support != foot;
  if (support_.switched) ++support_.switch_count;
  support_.support = foot;
  support_.initialised = true;
  com_in_support_frame(model_, kin_, state_.R_world_trunk, state_.omega_trunk_in_trunk, dt,
                       model_.config().kinematics.com_vel_filter_tau_s, support_);
  const double y = support_.com_in_support.y(), ydot = support_.com_vel_in_support.y();

  out.joint_count = static_cast<std::uint32_t>(dof);
  out.torque_enable = true;
  for (std::size_t j = 0; j < dof; ++j) {
    out.q_goal_rad[j] = model_.standing_pose()[j];
    out.stiffness[j] = 1.0;
  }

  if (start_walking_) {
    stage_.reset(t, +1);
    walking_ = true;
    start_walking_ = false;
  }
  CycleRecord& r = record_;
  r = CycleRecord{};
  if (walking_) {
    const int l_before = stage_.support_sign();
    const BalanceInput in{t,
                          y,
                          ydot,
                          support_.swing_sole_in_support.z(),
                          support_.com_in_support.x() - com_x_standing_,
                          support_.com_vel_in_support.x()};
    const BalanceOutput& b = stage_.update(in, out.q_goal_rad.data(), dof);
    flags |= kCycleWalking;
    if (b.exchanged) flags |= kCycleExchanged;
    if (b.command.clamped) flags |= kCycleClamped;
    if (!b.ik_ok) flags |= kCycleIkClamped;
    r.support_sign = static_cast<std::int8_t>(l_before);
    r.phase = static_cast<float>(b.phase);
    r.T_s = static_cast<float>(b.command.T);
    r.F_model_m = static_cast<float>(b.command.F_model);
    r.step_size_m = static_cast<float>(b.command.step_size);
    r.correction_m = static_cast<float>(b.learned_correction);
    r.controller_case = static_cast<std::uint8_t>(b.command.status);
    r.steps = static_cast<std::uint32_t>(b.steps);
    r.apex_error_m = static_cast<float>(stage_.learner().stats().last_error);
  } else {
    r.support_sign = static_cast<std::int8_t>(stage_.support_sign());
  }
  const Eigen::Matrix3d& R = state_.R_world_trunk;
  r.t_s = t;
  r.y_m = static_cast<float>(y);
  r.ydot_m_s = static_cast<float>(ydot);
  r.com_z_m = static_cast<float>(support_.com_in_support.z());
  r.roll_rad = static_cast<float>(std::atan2(R(2, 1), R(2, 2)));
  r.pitch_rad = static_cast<float>(-std::asin(std::clamp(R(2, 0), -1.0, 1.0)));
  r.cycle = cycles_++;
  r.flags = flags;
  return r;
}

}  // namespace capstep::control
