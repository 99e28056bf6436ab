#pragma once
/// One control cycle of the robot, the same on the real robot, on the emulated devices and in the
/// in-process simulation:
///
///   SensorFrame -> attitude estimate (IMU) -> kinematics: CoM in the support frame, the chain
///   rotated about the support foot to the IMU attitude -> capture-step controller + learner ->
///   stepping gait -> leg IK -> compliant actuation (stiffness per role, gravity feed-forward,
///   control/actuation) -> ActuatorCommand
///
/// The support frame is the gait's support foot: BalanceStage expects the CoM state in the frame of
/// the foot it stands on, and switches it at its own support exchange.
/// update() is a loop function: noexcept, allocation-free, no lock, no text; everything is sized
/// in the constructor from the model and the balance config.
#include <cstdint>

#include "control/actuation/actuation_config.hpp"
#include "control/actuation/actuation_stage.hpp"
#include "control/balance/balance_config.hpp"
#include "control/balance/balance_stage.hpp"
#include "control/cycle/device_guard.hpp"
#include "control/estimation/attitude_estimator.hpp"
#include "control/gait/model_leg_ik.hpp"
#include "control/kinematics/forward_kinematics.hpp"
#include "control/kinematics/support_frame.hpp"
#include "control/model/robot_model.hpp"
#include "control/model/robot_state.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

/// Flags of a CycleRecord.
enum CycleFlags : std::uint16_t {
  kCycleWalking = 1U << 0,    ///< the gait is running (else the robot holds the standing pose)
  kCycleExchanged = 1U << 1,  ///< the support exchanged in this cycle
  kCycleClamped = 1U << 2,    ///< the step size was clamped to the reachable range
  kCycleIkClamped = 1U << 3,  ///< a leg target was out of reach
  kCycleImuStale = 1U << 4,   ///< no fresh IMU sample this cycle
  kCycleJointStale = 1U << 5, ///< at least one joint reading was stale
  kCyclePushed = 1U << 6,     ///< a disturbance was applied before this cycle (push_n_s)
  kCycleFell = 1U << 7,       ///< the robot fell in this cycle and was reset
  /// A servo reached thermal.stop_walking_c (model config): the robot stands until that servo
  /// is at thermal.resume_walking_c, then walks on if it was asked to walk.
  kCycleThermalHold = 1U << 8,
  /// A device fault (DeviceGuard: a silent servo or IMU, a servo's hardware error, a low supply)
  /// stopped the walk: the robot stands until it clears, then walks on if it was asked to.
  kCycleDeviceHold = 1U << 9,
  kCycleSupplyWarning = 1U << 10,       ///< the supply is below faults.supply_warn_v
  kCycleTemperatureWarning = 1U << 11,  ///< a servo is above faults.temperature_warn_c
  /// Filled by the loop: parameters changed while running took effect in this cycle.
  kCycleParamsApplied = 1U << 12,
};

/// What one cycle saw and decided: the log record of the robot process and the input of the
/// experiment's figures. Trivially copyable, 96 bytes, so it travels through an SPSC ring.
struct CycleRecord {
  double t_s = 0.0;               ///< time of the sensor frame
  float y_m = 0.0F;               ///< CoM lateral position in the support frame (+y left)
  float ydot_m_s = 0.0F;          ///< CoM lateral velocity in the support frame
  float com_z_m = 0.0F;           ///< CoM height over the support sole
  float roll_rad = 0.0F, pitch_rad = 0.0F;  ///< estimated trunk attitude
  float phase = 0.0F;             ///< gait phase in [0, 1)
  float T_s = 0.0F;               ///< commanded time to the support exchange
  float F_model_m = 0.0F;         ///< model step offset F before learning (mirrored)
  float step_size_m = 0.0F;       ///< commanded foot-to-foot lateral step (signed)
  float correction_m = 0.0F;      ///< learned correction f subtracted from the step
  float apex_error_m = 0.0F;      ///< learner's last y_apex - alpha
  float compute_us = 0.0F;        ///< filled by the loop: compute time of this cycle
  float latency_us = 0.0F;        ///< filled by the loop: wake-up latency of this cycle
  float push_n_s = 0.0F;          ///< filled by the loop: lateral impulse applied (kCyclePushed)
  std::uint64_t cycle = 0;
  std::int8_t support_sign = 1;   ///< +1 right support, -1 left support
  std::uint8_t controller_case = 0;  ///< CaptureStepCase
  std::uint16_t flags = 0;        ///< CycleFlags
  std::uint32_t steps = 0;        ///< support exchanges since the last reset
};

class RobotCycle {
 public:
  /// Sizes everything; throws std::runtime_error / std::invalid_argument on a model or config that
  /// does not fit (bad balance parameters, gait feet the legs cannot reach).
  RobotCycle(const RobotModel& model, const BalanceConfig& balance,
             const ActuationConfig& actuation);
  /// With neutral_actuation_config(model): every joint stiff, no feed-forward.
  RobotCycle(const RobotModel& model, const BalanceConfig& balance);

  /// Back to standing: estimator restarted, gait stopped, pending learner states dropped (the
  /// learned table is kept). Call after a reset of the robot.
  void reset() noexcept;
  /// Start stepping at the next cycle (first support: the right foot) or stop and stand. A robot
  /// that stops walking stands where its feet are (see stance_q()), not in the model's standing
  /// pose: its feet did not land where the standing pose puts them, and holding that pose would
  /// make the legs push against each other through the ground (a hip roll servo then stalls).
  void set_walking(bool walking) noexcept;
  bool walking() const noexcept { return walking_; }
  /// The thermal guard stopped (or is stopping) the gait; a start waits until it lets go.
  bool thermal_hold() const noexcept { return thermal_hold_; }
  double max_servo_temperature_c() const noexcept { return max_temperature_c_; }
  /// A device fault stopped (or keeps) the robot standing; a start waits until it clears.
  bool device_hold() const noexcept { return device_hold_; }
  const DeviceGuard& device_guard() const noexcept { return device_guard_; }
  /// The operator cleared the servos' hardware errors (after `capstep dxl reboot`): the walk may
  /// resume once no servo reports one. Loop function.
  void clear_hardware_errors() noexcept { device_guard_.clear_hardware_errors(); }

  /// One cycle: `frame` in, `out` (all joints, torque on) out; returns the record of this cycle.
  const CycleRecord& update(const SensorFrame& frame, ActuatorCommand& out) noexcept;

  /// Seeds the attitude (e.g. from a known standing posture) instead of the first IMU sample.
  void set_attitude(const Eigen::Matrix3d& R_world_trunk) noexcept;

  const RobotModel& model() const noexcept { return model_; }
  const ModelLegIk& leg_ik() const noexcept { return ik_; }
  BalanceStage& balance() noexcept { return stage_; }
  const BalanceStage& balance() const noexcept { return stage_; }
  const AttitudeEstimatorData& attitude() const noexcept { return attitude_; }
  const ActuationStage& actuation() const noexcept { return actuation_; }
  /// A live change of the actuation's scales (ActuationStage::set_config). Loop-safe.
  void set_actuation_config(const ActuationConfig& config) noexcept {
    actuation_.set_config(config);
  }
  /// The joint references of the last cycle (gait or standing pose) before the actuation stage
  /// turned them into goals.
  const std::array<double, kMaxDof>& q_ref() const noexcept { return q_ref_; }
  const SupportFrameData& support() const noexcept { return support_; }
  const KinematicsData& kinematics() const noexcept { return kin_; }
  const CycleRecord& record() const noexcept { return record_; }
  /// Joint targets while standing after a walk: the standing pose with the legs moved to where
  /// the feet stand, the trunk centred over them. Valid when has_stance().
  const std::array<double, kMaxDof>& stance_q() const noexcept { return stance_q_; }
  bool has_stance() const noexcept { return stance_valid_; }
  double period_s() const noexcept { return period_s_; }
  /// Overrides the nominal cycle time (default: 1 / the model's servo rate), e.g. for a slower bus.
  void set_period(double period_s) noexcept { period_s_ = period_s; }

 private:
  const RobotModel& model_;
  ModelLegIk ik_;
  BalanceStage stage_;
  ActuationStage actuation_;
  std::array<double, kMaxDof> q_ref_{};
  AttitudeEstimatorModel attitude_model_;
  AttitudeEstimatorData attitude_;
  RobotState state_;
  KinematicsData kin_;
  SupportFrameData support_;
  CycleRecord record_;
  double period_s_ = 0.001;
  double com_x_standing_ = 0.0;  // [m] CoM x over the support sole, standing pose, upright trunk
  std::int64_t last_stamp_ns_ = 0;
  std::uint64_t cycles_ = 0;
  bool walking_ = false;
  bool start_walking_ = false;
  // Standing after a walk: captured from the measured feet in the first standing cycle.
  std::array<double, kMaxDof> stance_q_{};
  std::array<Eigen::Vector3d, 2> sole_standing_in_trunk_{};  // [left, right], standing pose
  bool capture_stance_ = false;
  bool stance_valid_ = false;
  void capture_stance() noexcept;
  // Thermal guard: stops at the next support exchange (both feet down), resumes when cool.
  bool thermal_hold_ = false;
  bool stop_at_exchange_ = false;
  bool walk_after_hold_ = false;
  std::size_t hold_joint_ = 0;  // the servo that started the hold
  double max_temperature_c_ = 0.0;
  void guard_temperature(const SensorFrame& frame) noexcept;
  // Device guard: stops at once (a fault may mean the data are wrong), resumes when it clears.
  DeviceGuard device_guard_;
  bool device_hold_ = false;
  bool walk_after_device_ = false;
  void guard_devices(const SensorFrame& frame) noexcept;
};

}  // namespace capstep::control
