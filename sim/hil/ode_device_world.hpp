#pragma once
/// The ODE world behind the device emulators of hardware-in-the-loop runs (`capstep run --hw hil`):
/// the simulation steps in real time on its own thread, the Dynamixel bus emulator reads and drives
/// its joints through ServoBackend, the CAN IMU emulator samples its IMU and compass through
/// ImuBackend. The real drivers then talk to the emulators over a pty and a socket, so the loop
/// runs exactly the code it runs on the robot.
///
/// Servo i is the i-th entry of servo_configs(): every servo of every joint in the model's joint
/// order (a joint with two servos in parallel lists both; the first one's goal drives the joint).
/// Servo angles are the servos' own: joint = direction * servo + zero_offset, as on the robot.
/// The physics thread alone touches the simulation; after each step it publishes the sensor
/// frame and ground truth under a short lock, so an emulator answering a read never waits for
/// a physics step (which would turn into a late reply the driver counts as a timeout).
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "control/model/robot_model.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "sim/emulators/can_imu_emulator.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"
#include "sim/emulators/servo_backend.hpp"
#include "sim/robot_description.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulation.hpp"

namespace capstep::sim {

/// Dynamixel model number of a configured servo model (control table address 0).
using control::dynamixel_model_number;

class OdeDeviceWorld final : public ServoBackend, public ImuBackend {
 public:
  OdeDeviceWorld(const control::RobotModel& model, const SimConfig& config);
  ~OdeDeviceWorld() override;
  OdeDeviceWorld(const OdeDeviceWorld&) = delete;
  OdeDeviceWorld& operator=(const OdeDeviceWorld&) = delete;

  /// Starts stepping in real time (the robot stands, servos torque-off until enabled).
  /// `rt_priority` > 0: SCHED_FIFO for the physics thread (keep it below the emulators' and the
  /// control loop's); ignored when not permitted.
  void start(int rt_priority = 0);
  void stop();

  /// What the emulator serves and the bus master expects, one entry per servo.
  const std::vector<EmulatedServoConfig>& emulated_servos() const noexcept { return emulated_; }
  const std::vector<dxl::ServoConfig>& servo_configs() const noexcept { return configs_; }

  // ServoBackend
  double present_position_rad(std::size_t i) override;
  double present_velocity_rad_s(std::size_t i) override;
  double present_current_a(std::size_t i) override;
  double present_voltage_v(std::size_t i) override;
  double present_temperature_c(std::size_t i) override;
  void set_goal_position_rad(std::size_t i, double goal_rad) override;
  void set_torque_enable(std::size_t i, bool enabled) override;
  /// The P gain the master wrote scales the simulated servo's own gain (its stiffness), so
  /// compliance commanded through the driver reaches the physics.
  void set_position_p_gain(std::size_t i, std::uint16_t p) override;
  /// Tests: the joint goals (model joint order, rad) the servos hold until a bus master writes
  /// others, e.g. to sit the robot down before a start-up. Joints 0..dof-1.
  void hold_pose(const std::array<double, kMaxJoints>& q_rad, std::size_t dof);
  /// The stiffness scale the simulated servo of `joint` runs at (1: its configured gain).
  double stiffness(std::size_t joint);
  // ImuBackend
  EmulatedImuSample imu_sample(std::int64_t t_ns) override;

  /// Ground truth, for the summary of a run.
  GroundTruth ground_truth();
  std::uint64_t physics_steps() const noexcept { return steps_.load(); }
  std::uint64_t physics_lag_steps() const noexcept { return lag_.load(); }
  /// The simulated robot fell and was reset to standing this many times.
  std::uint64_t falls() const noexcept { return falls_.load(); }
  /// The same count, for a loop that resets its controller when the world reset the robot.
  const std::atomic<std::uint64_t>& fall_counter() const noexcept { return falls_; }
  /// Simulated times (s) of the first falls (up to 256 kept).
  std::vector<double> fall_times_s();

 private:
  void run();

  RobotDescription description_;
  Simulation sim_;  // the physics thread's (and the constructor's) only
  std::mutex mutex_;  // guards command_, frame_, truth_: held for copies only
  ActuatorCommand command_;
  SensorFrame frame_;
  GroundTruth truth_;
  std::vector<double> fall_times_s_;  // capacity reserved: the physics thread never allocates
  ActuatorCommand step_command_;  // the physics thread's copies
  SensorFrame step_frame_;
  std::vector<EmulatedServoConfig> emulated_;
  std::vector<dxl::ServoConfig> configs_;
  std::vector<std::uint32_t> joint_of_servo_;
  std::vector<bool> drives_joint_;  // the first servo of its joint
  std::vector<bool> torque_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> steps_{0}, lag_{0}, falls_{0};
  std::thread thread_;
};

}  // namespace capstep::sim
