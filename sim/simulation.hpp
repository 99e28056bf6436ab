#pragma once
/// One simulated robot: the ODE world, a servo model per joint, the IMU and compass, pushes and
/// fall detection, advanced one physics step at a time. This is the engine behind
/// sim::SimulatedHardware (what the controller sees) and the ground truth tests and experiments
/// read (what the controller must never see).
///
/// Determinism: reset(seed) seeds the sensor noise and this world's own stream of ODE's random
/// generator, from which QuickStep's constraint reordering draws (sim/ode_random.hpp). Same seed
/// and config give a bit-identical run, whatever other worlds step at the same time in other
/// threads or in between in the same thread.
#include "drivers/hardware_interface.hpp"
#include "sim/imu_model.hpp"
#include "sim/robot_description.hpp"
#include "sim/servo_model.hpp"
#include "sim/sim_config.hpp"
#include "sim/world.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <vector>

namespace capstep::sim {

/// tilt: the trunk past fall.tilt_threshold_rad; non_foot_contact: a link other than a sole
/// touched the ground; sank: the trunk below fall.min_height_fraction of its standing height (a
/// collapse, or a robot without foot collision shapes falling through the floor).
enum class FallReason : std::uint8_t { none = 0, tilt = 1, non_foot_contact = 2, sank = 3 };
const char* to_string(FallReason r) noexcept;

/// Which side a lying robot lies on: prone on its front (trunk x axis down), supine on its back.
enum class Lying : std::uint8_t { prone = 0, supine = 1 };

/// What really happened (for tests and experiments only).
struct GroundTruth {
  double time_s = 0.0;
  Eigen::Vector3d com_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_vel_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_momentum = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_world_trunk = Eigen::Isometry3d::Identity();
  Eigen::Vector3d trunk_omega_in_world = Eigen::Vector3d::Zero();
  double trunk_tilt_rad = 0.0;  ///< angle between trunk z and world z
  ImuTruth imu;
  ContactSummary contacts;
  FallReason fall = FallReason::none;
};

class Simulation {
 public:
  Simulation(const RobotDescription& robot, const SimConfig& config);

  /// Back to the standing pose (robot.standing_q_rad, or zero) on the ground at t = 0, servo
  /// and sensor state cleared, noise and ODE's QuickStep reordering seeded with `seed`.
  void reset(std::uint64_t seed);
  /// After a fall: standing pose again, time and noise streams continue.
  void reset_to_standing();

  /// The robot lying on the ground in the posture `q_rad` (one angle per joint), turned `yaw_rad`
  /// about the vertical and rolled `roll_rad` about its own forward axis, at rest; servo state
  /// cleared, the servos holding `q_rad`, the fall flag cleared (it latches again when the robot
  /// is still lying on the next step). Time and noise streams continue. For get-up tests.
  void place_lying(Lying side, const double* q_rad, double yaw_rad, double roll_rad);
  /// Re-arms the fall detection (after a get-up).
  void clear_fall() noexcept { fall_ = FallReason::none; }

  /// Latches the command; with servo.command_delay_cycles = 1 it takes effect one call later.
  void set_command(const ActuatorCommand& cmd) noexcept;
  /// One physics step. Loop function (noexcept, allocation-free).
  void step() noexcept;
  /// Steps until `duration_s` more simulated time has passed (rounded to whole steps).
  void advance(double duration_s) noexcept;
  /// Sensor readings as the devices give them (quantised, noisy) into `frame`. Loop function.
  /// The IMU part is the latest sample; `imu.stale` and `imu.age_cycles` are the caller's to set
  /// from `imu().latest().sample_count` (SimulatedHardware does): a frame left stale keeps the
  /// attitude estimator from ever starting. Drive a controller through SimulatedHardware.
  void read_sensors(SensorFrame& frame) const noexcept;

  /// Adds a horizontal (or any) impulse J (N*s) at the CoM: every body's velocity changes by
  /// J/M, so the linear momentum changes by exactly J and the angular momentum about the CoM
  /// not at all.
  void push_impulse(const Eigen::Vector3d& J_in_world) noexcept;
  /// A force F (N) at the CoM for `duration_s` from now (distributed as F*m_i/M per body).
  void push_force(const Eigen::Vector3d& F_in_world, double duration_s) noexcept;

  GroundTruth ground_truth() const noexcept;
  FallReason fall() const noexcept { return fall_; }
  /// The trunk origin's height above the ground in the standing pose (of the last reset).
  double standing_trunk_height_m() const noexcept { return trunk_height_standing_m_; }
  double time_s() const noexcept { return world_.time_s(); }
  double step_s() const noexcept { return world_.step_s(); }
  std::size_t joint_count() const noexcept { return world_.joint_count(); }
  World& world() noexcept { return world_; }
  const World& world() const noexcept { return world_; }
  const ServoState& servo_state(std::size_t j) const noexcept { return servo_states_[j]; }
  const ServoParams& servo_params(std::size_t j) const noexcept { return servo_params_[j]; }
  const ImuModel& imu() const noexcept { return imu_; }
  double supply_voltage_v() const noexcept { return supply_v_; }
  const SimConfig& config() const noexcept { return config_; }

 private:
  ImuTruth imu_truth() const noexcept;
  /// Servo and sensor state cleared, the servos holding `q_hold_rad`, no push, no fall.
  void restart_servos(const double* q_hold_rad) noexcept;
  void check_fall() noexcept;

  SimConfig config_;
  World world_;
  ImuModel imu_;
  std::vector<ServoParams> servo_params_;
  std::vector<ServoState> servo_states_;
  std::vector<ServoDrive> drives_;
  std::vector<double> standing_q_;
  ActuatorCommand active_{};
  ActuatorCommand pending_{};
  bool has_pending_ = false;
  double nominal_v_ = 12.0;
  double supply_v_ = 12.0;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double push_until_s_ = -1.0;
  Eigen::Vector3d imu_vel_before_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_acc_ = Eigen::Vector3d::Zero();
  FallReason fall_ = FallReason::none;
  double trunk_height_standing_m_ = 0.0;  // trunk origin above the ground, standing pose
};

}  // namespace capstep::sim
