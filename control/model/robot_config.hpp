#pragma once
/// The validated contents of config/robot.yaml: per-joint servos, sensor mounting, servo rate,
/// standing pose, estimator and kinematics parameters. Parsed by `load_robot_config`; every key is
/// checked (unknown, missing, wrong type or out of range keys are errors naming file, line and key).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace capstep::control {

inline constexpr std::size_t kMaxServosPerJoint = 2;

/// Servo models known to capstep (ROBOTIS MX series, Protocol 2.0 firmware).
/// Protocol 2.0 servos with the X-series control table (MX(2.0) firmware and the X series share it).
enum class ServoModel : std::uint8_t { mx106_2, mx64_2, mx28_2, xm540_w270 };
inline constexpr std::size_t kServoModels = 4;

/// Name as written in the config ("MX-106-2.0", ...).
const char* servo_model_name(ServoModel m) noexcept;

/// The Dynamixel Model Number (control table address 0) of a servo model, which start-up checks
/// each servo against.
std::uint16_t dynamixel_model_number(ServoModel m) noexcept;

/// Stall torque (N m) and no-load speed (rad/s) of one servo at `supply_v`, interpolated linearly
/// between the e-manual's 11.1 / 12 / 14.8 V figures. Precondition: 11.1 <= supply_v <= 14.8.
struct ServoRating {
  double stall_torque_nm;
  double no_load_speed_rad_s;
};
ServoRating servo_rating(ServoModel m, double supply_v) noexcept;

struct ServoConfig {
  int id = 0;
  int direction = 1;
  double zero_offset_rad = 0.0;
};

struct JointConfig {
  std::string name;
  ServoModel model = ServoModel::mx106_2;
  std::vector<ServoConfig> servos;
  int line = 0;  ///< line in the config file (for error messages)
  /// Optional `limits_deg: [lower, upper]`: the limits of a URDF `continuous` joint (which has
  /// none), or tighter limits for a revolute one (within its URDF limits).
  bool has_limits = false;
  double lower_rad = 0.0, upper_rad = 0.0;
  int limits_line = 0;
};

struct SensorConfig {
  std::string link;
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
  int line = 0;  ///< line of its `link` key in the config file (for error messages)
};

/// The URDF links of the sole frames (config `soles`): per foot, on the sole plate under the
/// ankle axes, z normal to the sole, x forward. Each foot's leg is the chain of revolute joints
/// from the trunk to its sole.
struct SoleConfig {
  std::string left, right;
  int line_left = 0, line_right = 0;  ///< lines in the config file
};

/// Mahony attitude filter and magnetometer heading parameters (control/estimation).
struct EstimatorParams {
  double kp_acc = 1.0;            ///< accelerometer correction gain (1/s)
  double ki_acc = 0.1;            ///< gyro bias integral gain (1/s^2)
  /// The same two while stepping: the trunk's sideways acceleration is not a tilt (robot.yaml).
  double kp_acc_stepping = 0.1;   ///< (1/s)
  double ki_acc_stepping = 0.0;   ///< (1/s^2)
  double acc_gate_m_s2 = 1.5;     ///< no correction when | |acc| - g | is larger (impacts)
  double kp_mag = 0.5;            ///< heading correction gain (1/s)
  double ki_mag = 0.05;           ///< gyro bias integral gain from the heading error (1/s^2)
  double mag_gate = 0.5;          ///< no heading correction when |m| deviates by this fraction
  double bias_limit_rad_s = 0.1;  ///< clamp of the estimated gyro bias
  double declination_rad = 0.0;   ///< magnetic declination, east positive
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();  ///< subtracted from raw magnetometer
};

struct KinematicsParams {
  double support_hysteresis_m = 0.005;
  double com_vel_filter_tau_s = 0.005;
};

/// Servo temperature guard (RobotCycle): a servo past its temperature limit drops its torque
/// (Dynamixel shutdown) and the robot falls. At stop_walking_c the robot finishes its step and
/// stands where its feet are, which unloads the hip roll servos; when that servo is at
/// resume_walking_c it walks on.
struct ThermalParams {
  double stop_walking_c = 75.0;
  double resume_walking_c = 65.0;
};

/// Device faults while running (RobotCycle's DeviceGuard): how long a servo or the IMU may be
/// silent before the robot stops walking and stands, and the supply and temperature levels that
/// warn and stop. A servo's hardware error stops the walk until it is cleared on request.
struct FaultParams {
  double joint_silent_stop_s = 0.1;   ///< a servo's last value is held this long, then: stand
  double imu_silent_stop_s = 0.1;     ///< no fresh IMU sample this long: stand
  double supply_warn_v = 10.8;        ///< below it: a warning (status line, log)
  double supply_stop_v = 9.9;         ///< below it for supply_debounce_s: stand
  double supply_debounce_s = 2.0;     ///< sags shorter than this (current peaks) pass
  double temperature_warn_c = 70.0;   ///< a warning before thermal.stop_walking_c
};

struct RobotConfig {
  double servo_rate_hz = 1000.0;
  double supply_voltage_v = 12.0;
  std::vector<JointConfig> joints;
  std::vector<std::pair<std::string, double>> standing_pose_rad;  ///< joint name, angle
  std::vector<int> standing_pose_lines;  ///< line of each standing_pose_rad entry
  SensorConfig imu, compass;
  SoleConfig soles;
  /// Optional `mesh_search_path`: folders (absolute, or relative to the config file's folder) in
  /// which a `package://NAME/...` mesh path looks for the folder NAME, before ROS_PACKAGE_PATH.
  std::vector<std::string> mesh_search_path;
  int mesh_search_path_line = 0;
  EstimatorParams estimator;
  KinematicsParams kinematics;
  ThermalParams thermal;  ///< optional section `thermal` (defaults above)
  FaultParams faults;     ///< optional section `faults` (defaults above)
};

/// Parses and validates a robot config; `name` is used in error messages. Throws std::runtime_error.
RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& name);

}  // namespace capstep::control
