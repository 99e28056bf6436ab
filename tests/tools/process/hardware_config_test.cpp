// config/hardware.yaml: the shipped file loads and resolves every joint to a bus; each kind of
// mistake is an error naming the file, the line, the key and the fix.
#include "tools/process/hardware_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace capstep::tools {
namespace {

const std::string kShipped = std::string(CAPSTEP_SOURCE_DIR) + "/config/hardware.yaml";

const control::RobotModel& robot() {
  static const control::RobotModel m =
      control::RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

std::string shipped_text() {
  std::ifstream in(kShipped);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = shipped_text();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

int line_of(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  EXPECT_NE(pos, std::string::npos) << what;
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

std::string error_of(const std::string& text) {
  try {
    parse_hardware_config(text, "hw.yaml", robot());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(HardwareConfig, ShippedFileLoadsEveryJointOnOneBus) {
  const HardwareConfig hw = load_hardware_config(kShipped, robot());
  ASSERT_EQ(hw.buses.size(), 3u);
  EXPECT_EQ(hw.buses[0].name, "left_leg");
  EXPECT_EQ(hw.buses[0].device, "/dev/ttyUSB0");
  EXPECT_EQ(hw.buses[0].baud, 4'000'000u);
  std::vector<int> count(robot().dof(), 0);
  for (const auto& b : hw.buses)
    for (auto j : b.joints) ++count[j];
  for (std::size_t j = 0; j < robot().dof(); ++j)
    EXPECT_EQ(count[j], 1) << robot().joint(j).name;
  EXPECT_EQ(hw.buses[0].joints[0], robot().joint_index("left_hip_yaw"));
  ASSERT_TRUE(hw.has_imu);
  EXPECT_EQ(hw.imu.link, ImuLink::can_interface);
  EXPECT_EQ(hw.imu.endpoint, "can0");
  EXPECT_EQ(hw.imu.ids.quaternion, 0x021u);
  EXPECT_EQ(hw.imu.ids.magnetic_field, 0x041u);
  EXPECT_DOUBLE_EQ(hw.supply_nominal_v, robot().config().supply_voltage_v);
  EXPECT_DOUBLE_EQ(hw.supply_minimum_v, 10.5);
  EXPECT_DOUBLE_EQ(hw.temperature_limit_c, 70.0);
  EXPECT_EQ(hw.setup.return_delay_2us, 0);
  EXPECT_EQ(hw.setup.status_return_level, 1);
  EXPECT_EQ(hw.setup.probe_timeout_ns, 50'000'000);
  const std::size_t knee = robot().joint_index("left_knee");
  EXPECT_NEAR(hw.crouch_q_rad[knee], 80.0 * 3.14159265358979 / 180.0, 1e-9);
  const std::size_t elbow = robot().joint_index("left_elbow");  // not listed: standing pose
  EXPECT_DOUBLE_EQ(hw.crouch_q_rad[elbow], robot().standing_pose()[elbow]);
  EXPECT_EQ(hw.dof, robot().dof());
}

TEST(HardwareConfig, UnixSocketHookReplacesTheInterface) {
  const HardwareConfig hw = parse_hardware_config(
      replaced("interface: can0", "unix_socket: /tmp/imu.sock"), "hw.yaml", robot());
  EXPECT_EQ(hw.imu.link, ImuLink::unix_socket);
  EXPECT_EQ(hw.imu.endpoint, "/tmp/imu.sock");
}

TEST(HardwareConfig, WithoutImuSectionThereIsNoImu) {
  std::string s = shipped_text();
  const auto from = s.find("\nimu:");
  const auto to = s.find("\n# The servo supply");
  s.erase(from, to - from);
  EXPECT_FALSE(parse_hardware_config(s, "hw.yaml", robot()).has_imu);
}

TEST(HardwareConfig, UnknownKeyNamesFileLineKeyAndAllowedKeys) {
  const std::string text = replaced("temperature_limit_c: 70.0", "temperature_limit_c: 70.0\ntemp_max: 3");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("hw.yaml:" + std::to_string(line_of(text, "temp_max")) + ": temp_max: unknown key"),
            std::string::npos) << e;
  EXPECT_NE(e.find("temperature_limit_c"), std::string::npos) << e;
}

TEST(HardwareConfig, DuplicateKeyIsAnError) {
  const std::string text = replaced("  minimum_v: 10.5", "  minimum_v: 10.5\n  minimum_v: 9.0");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("hw.yaml:" + std::to_string(line_of(text, "  minimum_v: 9.0")) +
                   ": supply.minimum_v: duplicate key"),
            std::string::npos) << e;
}

TEST(HardwareConfig, MissingKeySaysWhatToAdd) {
  const std::string e = error_of(replaced("  minimum_v: 10.5\n", ""));
  EXPECT_NE(e.find("supply.minimum_v: missing key; add `minimum_v:`"), std::string::npos) << e;
}

TEST(HardwareConfig, UnknownJointListsTheModelsJoints) {
  const std::string text = replaced("joints: [left_hip_yaw,", "joints: [left_hip_yawn,");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("hw.yaml:" + std::to_string(line_of(text, "left_hip_yawn")) +
                   ": servo_buses[0].joints[0]: no actuated joint 'left_hip_yawn'"),
            std::string::npos) << e;
  EXPECT_NE(e.find("left_hip_yaw, left_hip_roll"), std::string::npos) << e;
}

TEST(HardwareConfig, JointOnNoBusIsNamed) {
  const std::string e = error_of(replaced(" neck_yaw, head_pitch]", " head_pitch]"));
  EXPECT_NE(e.find("joint(s) neck_yaw on no bus"), std::string::npos) << e;
}

TEST(HardwareConfig, JointOnTwoBusesIsNamed) {
  const std::string e = error_of(replaced(" neck_yaw, head_pitch]", " neck_yaw, head_pitch, left_knee]"));
  EXPECT_NE(e.find("joint left_knee is already on bus left_leg"), std::string::npos) << e;
}

TEST(HardwareConfig, OneAdapterPerBus) {
  const std::string e = error_of(replaced("/dev/ttyUSB1", "/dev/ttyUSB0"));
  EXPECT_NE(e.find("servo_buses[1].device: device /dev/ttyUSB0 is also bus left_leg's"),
            std::string::npos) << e;
}

TEST(HardwareConfig, BaudMustBeADynamixelRate) {
  const std::string e = error_of(replaced("baud: 4000000", "baud: 250000"));
  EXPECT_NE(e.find("servo_buses[0].baud: not a Dynamixel baud rate; use 9600"), std::string::npos)
      << e;
}

TEST(HardwareConfig, NominalSupplyMustMatchTheRobotConfig) {
  const std::string e = error_of(replaced("nominal_v: 12.0", "nominal_v: 14.8"));
  EXPECT_NE(e.find("supply.nominal_v: nominal 14.8 V differs from the robot config's "
                   "supply_voltage_v 12 V"),
            std::string::npos) << e;
}

TEST(HardwareConfig, MinimumAboveNominalIsOutOfRange) {
  const std::string e = error_of(replaced("minimum_v: 10.5", "minimum_v: 12.5"));
  EXPECT_NE(e.find("supply.minimum_v: value 12.5 out of range; use a value in [5, 12]"),
            std::string::npos) << e;
}

TEST(HardwareConfig, ImuNeedsExactlyOneEndpoint) {
  EXPECT_NE(error_of(replaced("interface: can0", "interface: can0\n  unix_socket: /tmp/s"))
                .find("imu: both interface and unix_socket given"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("  interface: can0\n", "")).find("imu: no interface given"),
            std::string::npos);
}

TEST(HardwareConfig, MessageIdsAreElevenBitAndDistinct) {
  EXPECT_NE(error_of(replaced("quaternion: 0x021", "quaternion: 0x821"))
                .find("imu.message_ids.quaternion: value 0x821 out of range; use a value in [0, 2047]"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("quaternion: 0x021", "quaternion: 0x032"))
                .find("quaternion and rate_of_turn share the ID 50"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("quaternion: 0x021", "quaternion: 0x02g"))
                .find("expected a whole number, got '0x02g'"),
            std::string::npos);
}

TEST(HardwareConfig, ReturnDelayCountsInTwoMicroseconds) {
  EXPECT_NE(error_of(replaced("return_delay_us: 0", "return_delay_us: 3"))
                .find("servo_setup.return_delay_us: not a multiple of 2 us"),
            std::string::npos);
  const HardwareConfig hw = parse_hardware_config(
      replaced("return_delay_us: 0", "return_delay_us: 40"), "hw.yaml", robot());
  EXPECT_EQ(hw.setup.return_delay_2us, 20);
}

TEST(HardwareConfig, CrouchPoseWithinTheJointLimits) {
  const std::string e = error_of(replaced("left_knee: 80.0", "left_knee: 400.0"));
  EXPECT_NE(e.find("shutdown.crouch_pose_deg.left_knee: value 400 out of range"), std::string::npos)
      << e;
  EXPECT_NE(error_of(replaced("left_knee: 80.0", "left_kne: 80.0"))
                .find("no actuated joint 'left_kne'"),
            std::string::npos);
}

TEST(HardwareConfig, MissingFileNamesTheExample) {
  try {
    load_hardware_config("/nonexistent/hardware.yaml", robot());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hardware.yaml: cannot read the hardware "
                                         "file; pass --hardware FILE"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace capstep::tools
