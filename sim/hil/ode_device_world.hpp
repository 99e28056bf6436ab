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
/// Not real time itself: the emulators' and the physics thread synchronise on one mutex.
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
std::uint16_t dynamixel_model_number(control::ServoModel model) noexcept;

class OdeDeviceWorld final : public ServoBackend, public ImuBackend {
 public:
  OdeDeviceWorld(const control::RobotModel& model, const SimConfig& config);
  ~OdeDeviceWorld() override;
  OdeDeviceWorld(const OdeDeviceWorld&) = delete;
  OdeDeviceWorld& operator=(const OdeDeviceWorld&) = delete;

  /// Starts stepping in real time (the robot stands, servos torque-off until enabled).
  void start();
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
  // ImuBackend
  EmulatedImuSample imu_sample(std::int64_t t_ns) override;

  /// Ground truth, for the summary of a run.
  GroundTruth ground_truth();
  std::uint64_t physics_steps() const noexcept { return steps_.load(); }
  std::uint64_t physics_lag_steps() const noexcept { return lag_.load(); }
  /// The simulated robot fell and was reset to standing this many times.
  std::uint64_t falls() const noexcept { return falls_.load(); }

 private:
  void run();

  RobotDescription description_;
  std::mutex mutex_;  // guards sim_, command_, frame_
  Simulation sim_;
  ActuatorCommand command_;
  SensorFrame frame_;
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
