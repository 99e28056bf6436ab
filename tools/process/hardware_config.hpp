#pragma once
/// The validated contents of config/hardware.yaml: where the robot's devices are (servo buses,
/// the CAN IMU) and what `capstep run --hw real` checks and sets at start-up and shutdown. Joint
/// names are resolved against the robot model once here; everything after sees joint indices.
/// Load time only (allocates, throws std::runtime_error naming the file, line, key and the fix).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "control/model/robot_model.hpp"
#include "drivers/can/xsens.hpp"

namespace capstep::tools {

/// One servo bus: a serial adapter and the joints whose servos are on it.
struct ServoBusConfig {
  std::string name;
  std::string device;  ///< e.g. /dev/ttyUSB0
  std::uint32_t baud = 0;
  std::vector<std::uint32_t> joints;  ///< model joint indices
};

/// How the IMU's CAN frames reach the process.
enum class ImuLink : std::uint8_t {
  can_interface,  ///< a SocketCAN interface (can0, vcan0)
  unix_socket,    ///< test/emulation hook: a SOCK_SEQPACKET unix socket of can_frame records
};

struct ImuDeviceConfig {
  ImuLink link = ImuLink::can_interface;
  std::string endpoint;  ///< the interface name or the socket path
  can::XsensIds ids{};
};

/// Control-table items start-up writes before torque is enabled.
struct ServoSetup {
  std::uint8_t return_delay_2us = 0;     ///< addr 9
  std::uint8_t status_return_level = 1;  ///< addr 68
  std::uint16_t position_i_gain = 0;     ///< addr 82
  std::uint16_t position_d_gain = 0;     ///< addr 80
  std::int64_t probe_timeout_ns = 50'000'000;
};

struct HardwareConfig {
  std::string file;  ///< where it was loaded from (for messages)
  std::vector<ServoBusConfig> buses;
  bool has_imu = false;
  ImuDeviceConfig imu;
  double supply_nominal_v = 12.0;
  double supply_minimum_v = 10.5;
  double temperature_limit_c = 70.0;
  ServoSetup setup;
  double max_joint_velocity_rad_s = 0.6;
  double max_joint_acceleration_rad_s2 = 2.0;
  double shutdown_stand_s = 1.0;
  std::size_t dof = 0;
  std::array<double, kMaxJoints> crouch_q_rad{};  ///< model joint order
};

/// Parses and validates `yaml_text` (`name` in messages) against `model`: every actuated joint on
/// exactly one bus, known joint names only, nominal supply = the model's supply_voltage_v.
HardwareConfig parse_hardware_config(const std::string& yaml_text, const std::string& name,
                                     const control::RobotModel& model);
/// Reads `path` and parses it; a missing file names the shipped example.
HardwareConfig load_hardware_config(const std::string& path, const control::RobotModel& model);

}  // namespace capstep::tools
