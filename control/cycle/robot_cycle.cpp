#include "control/cycle/robot_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "control/physical_constants.hpp"

namespace capstep::control {

static_assert(std::is_trivially_copyable_v<CycleRecord>);
static_assert(sizeof(CycleRecord) <= 96);

namespace {
constexpr float kLargestPhaseBelowOne = 1.0F - 0x1p-24F;  // nextafter(1.0f, 0.0f)
static_assert(kLargestPhaseBelowOne < 1.0F && kLargestPhaseBelowOne + 0x1p-24F == 1.0F);
}  // namespace

RobotCycle::RobotCycle(const RobotModel& model, const BalanceConfig& balance)
    : RobotCycle(model, balance, neutral_actuation_config(model)) {}

RobotCycle::RobotCycle(const RobotModel& model, const BalanceConfig& balance,
                       const ActuationConfig& actuation)
    : model_(model),
      ik_(model),
      stage_(balance, ik_, ik_.leg_joints()),
      actuation_(model, actuation),
      attitude_model_(make_attitude_estimator_model(model)),
      state_(model),
      kin_(model),
      period_s_(1.0 / model.config().servo_rate_hz),
      device_guard_(model.config().faults) {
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
  for (const Foot f : {Foot::left, Foot::right}) {
    sole_standing_in_trunk_[static_cast<std::size_t>(f)] =
        kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(f))].p;
  }
  stance_q_ = model.standing_pose();
  reset();
}

void RobotCycle::reset() noexcept {
  reset_attitude(attitude_);
  support_ = SupportFrameData{};
  walking_ = false;
  start_walking_ = false;
  capture_stance_ = false;
  stance_valid_ = false;  // reset: the robot is put back in the standing pose
  stop_at_exchange_ = false;  // a thermal hold stays until the servos have cooled
  last_stamp_ns_ = 0;
  // A reset robot has rebooted servos (the simulation's come back without errors); one that
  // still reports an error latches the guard again at the next cycle.
  device_guard_.clear_hardware_errors();
  stage_.reset(0.0, +1);
}

void RobotCycle::set_walking(bool walking) noexcept {
  if (device_hold_) {  // remembered; the walk starts when the fault clears
    walk_after_device_ = walking;
    if (walking) return;
  }
  if (thermal_hold_) {  // remembered; the guard starts the gait when the servos have cooled
    walk_after_hold_ = walking;
    if (walking) return;
    stop_at_exchange_ = false;
  }
  if (walking && !walking_) start_walking_ = true;
  if (!walking) {
    if (walking_) capture_stance_ = true;
    walking_ = false;
    start_walking_ = false;
  }
}

// A Dynamixel past its temperature limit drops its torque and the robot falls: the loaded hip roll
// servos of the stepping 13.5 kg robot reach 80 C in under 3 minutes (docs/capture_steps.md).
// Standing where the feet are unloads them. The gait stops at its next support exchange, when
// both feet are down, not in mid-step.
void RobotCycle::guard_temperature(const SensorFrame& frame) noexcept {
  double hottest = 0.0;
  std::size_t hottest_joint = 0;
  const std::size_t n = std::min<std::size_t>(frame.joint_count, frame.temperature_c.size());
  for (std::size_t j = 0; j < n; ++j) {
    if (frame.status[j] != JointStatus::missing && frame.temperature_c[j] > hottest) {
      hottest = frame.temperature_c[j];
      hottest_joint = j;
    }
  }
  max_temperature_c_ = hottest;
  const ThermalParams& p = model_.config().thermal;
  if (!thermal_hold_ && hottest >= p.stop_walking_c) {
    thermal_hold_ = true;
    hold_joint_ = hottest_joint;
    walk_after_hold_ = walking_ || start_walking_;
    start_walking_ = false;
    stop_at_exchange_ = walking_;
  } else if (thermal_hold_ && hold_joint_ < n && frame.temperature_c[hold_joint_] <= p.resume_walking_c) {
    // The servo that stopped the walk has cooled. (Standing warms the knees, so
    // waiting for every servo could keep the robot standing for good.)
    thermal_hold_ = false;
    stop_at_exchange_ = false;
    if (walk_after_hold_ && !walking_) start_walking_ = true;
    walk_after_hold_ = false;
  }
}

// A device fault stops the walk in this cycle, not at the next exchange as the thermal guard
// does: a silent IMU or servo means the controller's inputs may be wrong.
void RobotCycle::guard_devices(const SensorFrame& frame) noexcept {
  device_guard_.update(frame, period_s_);
  if (device_guard_.stop_walking()) {
    if (!device_hold_) {
      device_hold_ = true;
      walk_after_device_ = false;
    }
    // Whoever asked for a walk meanwhile (the thermal guard letting go included) waits.
    walk_after_device_ = walk_after_device_ || walking_ || start_walking_;
    start_walking_ = false;
    if (walking_) {
      walking_ = false;
      capture_stance_ = true;
    }
  } else if (device_hold_) {
    device_hold_ = false;
    if (walk_after_device_) {
      if (thermal_hold_) {
        walk_after_hold_ = true;
      } else if (!walking_) {
        start_walking_ = true;
      }
    }
    walk_after_device_ = false;
  }
}

// The feet keep the placement the last steps gave them (relative to each other); the trunk goes
// back to the standing height, upright, centred over them. Uses this cycle's forward kinematics
// of the measured joints.
void RobotCycle::capture_stance() noexcept {
  std::array<Eigen::Vector3d, 2> measured;
  for (const Foot f : {Foot::left, Foot::right}) {
    measured[static_cast<std::size_t>(f)] =
        kin_.X_trunk_link[static_cast<std::size_t>(model_.sole_link(f))].p;
  }
  const Eigen::Vector3d measured_mid = 0.5 * (measured[0] + measured[1]);
  const Eigen::Vector3d standing_mid = 0.5 * (sole_standing_in_trunk_[0] + sole_standing_in_trunk_[1]);
  stance_q_ = model_.standing_pose();
  bool ok = true;
  for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
    const auto i = static_cast<std::size_t>(leg);
    Eigen::Vector3d target = sole_standing_in_trunk_[i];
    target.head<2>() += (measured[i] - measured_mid).head<2>() -
                        (sole_standing_in_trunk_[i] - standing_mid).head<2>();
    const Eigen::Vector3d p = target - ik_.leg(leg).hip_in_trunk;
    FootTarget t;
    t.p_hip_sole = {p.x(), p.y(), p.z()};
    LegAngles q{};
    ok &= ik_.solve(leg, t, q);
    const auto& idx = ik_.leg(leg).q_index;
    for (std::size_t k = 0; k < 6; ++k) stance_q_[static_cast<std::size_t>(idx[k])] = q[k];
  }
  stance_valid_ = ok && measured[0].allFinite() && measured[1].allFinite();
  if (!stance_valid_) stance_q_ = model_.standing_pose();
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
  update_attitude(attitude_model_, attitude_, frame.imu, dt, walking_);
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
  guard_temperature(frame);
  if (thermal_hold_) flags |= kCycleThermalHold;
  guard_devices(frame);
  if (device_hold_) flags |= kCycleDeviceHold;
  if (device_guard_.supply_warning()) flags |= kCycleSupplyWarning;
  if (device_guard_.temperature_warning()) flags |= kCycleTemperatureWarning;
  if (capture_stance_ && !walking_) {
    capture_stance();
    capture_stance_ = false;
  }
  const std::array<double, kMaxDof>& hold = stance_valid_ ? stance_q_ : model_.standing_pose();
  for (std::size_t j = 0; j < dof; ++j) {
    out.q_goal_rad[j] = hold[j];
    out.stiffness[j] = 1.0;
  }

  if (start_walking_) {
    stage_.reset(t, +1);
    walking_ = true;
    start_walking_ = false;
    stance_valid_ = false;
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
    if (b.exchanged && stop_at_exchange_) {  // both feet down: stand from the next cycle on
      walking_ = false;
      stop_at_exchange_ = false;
      capture_stance_ = true;
    }
    if (b.command.clamped) flags |= kCycleClamped;
    if (!b.ik_ok) flags |= kCycleIkClamped;
    r.support_sign = static_cast<std::int8_t>(l_before);
    // A double phase just below 1 rounds to 1.0f; the record promises [0, 1).
    r.phase = std::min(static_cast<float>(b.phase), kLargestPhaseBelowOne);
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
  // Compliant actuation: the references (the gait's, or the pose the robot stands in) become
  // goals with each joint's stiffness for its role and the gravity feed-forward of the measured
  // posture, the weight on the gait's support foot (shared while both feet carry it).
  std::copy_n(out.q_goal_rad.begin(), dof, q_ref_.begin());
  double share_left = 0.5;
  if (walking_) {
    const double a = stage_.gait().params().lift_start_phase;
    const double phase = stage_.gait().phase();
    const double share_support = a > 0.0 && phase < a ? 0.5 + 0.5 * phase / a : 1.0;
    share_left = stage_.support_sign() < 0 ? share_support : 1.0 - share_support;
  }
  // Standing, and the start-up steps that launch the sway (the pendulum starts at rest midway
  // between the feet and must be given its speed by the legs): every joint at its stand scale.
  const bool launching =
      walking_ && stage_.output().steps <
                      static_cast<std::uint64_t>(stage_.config().startup_open_loop_steps);
  actuation_.set_standing(!walking_ || launching);
  // A compliant stance leg still holds a CoM pushed back over its own sole.
  const double stiff_within = actuation_.config().stance_stiff_within_m;
  const double ym_support = stage_.support_sign() * support_.com_in_support.y();
  actuation_.set_stance_blend(stiff_within > 0.0 ? (stiff_within - ym_support) / stiff_within
                                                 : 0.0);
  // In single support the body falls as the controller's pendulum, ydd = omega^2 y about the
  // support sole, and the feed-forward holds the posture in the CoM's accelerating frame: gravity
  // minus that acceleration. Static gravity alone would make the stance ankle hold the whole
  // body's weight moment, i.e. stop the pendulum the capture step is computed for.
  Eigen::Vector3d g_in_trunk =
      state_.R_world_trunk.transpose() * Eigen::Vector3d(0.0, 0.0, -kStandardGravity);
  if (walking_) {
    // The model's pendulum (sqrt(g/h) about the sole), not the identified one: the feed-forward
    // is part of the plant `capstep identify` measures, and must not change with what it wrote.
    const double w = stage_.config().controller.omega_gravity;
    const Eigen::Vector3d y_support_in_trunk = support_.R_support_trunk.row(1).transpose();
    g_in_trunk -= (w * w * support_.com_in_support.y()) * y_support_in_trunk;
  }
  actuation_.update(kin_, g_in_trunk, share_left, q_ref_.data(), out);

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
