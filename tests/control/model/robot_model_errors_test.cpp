// Malformed URDF and config files (written to temporary files) must be rejected with an error that
// names the file, the line, the element and the fix.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "control/model/robot_model.hpp"
#include "tests/control/model/text_edits.hpp"

namespace capstep::control {
namespace {

using test::colon_line;
using test::line_of;
using test::replace_once;
using test::slurp;

const std::string kUrdfText = slurp(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf");
const std::string kYamlText = slurp(std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

struct TempFile {
  explicit TempFile(const std::string& text, const char* suffix) {
    char tmpl[] = "/tmp/capstep_model_XXXXXX";
    const int fd = mkstemp(tmpl);
    close(fd);
    unlink(tmpl);
    path = std::string(tmpl) + suffix;
    std::ofstream(path) << text;
  }
  ~TempFile() { unlink(path.c_str()); }
  std::string path;
};

// Loads the given texts from temp files and returns the error message ("" if it loaded).
std::string load_error(const std::string& urdf, const std::string& yaml, std::string* urdf_path = nullptr,
                       std::string* yaml_path = nullptr) {
  TempFile u(urdf, ".urdf"), y(yaml, ".yaml");
  if (urdf_path) *urdf_path = u.path;
  if (yaml_path) *yaml_path = y.path;
  try {
    (void)RobotModel::load(u.path, y.path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The link's <inertial> block, by link name.
std::string inertial_block(const std::string& link) {
  const auto start = kUrdfText.find("<link name=\"" + link + "\">");
  const auto a = kUrdfText.find("<inertial>", start);
  const auto b = kUrdfText.find("</inertial>", a) + std::string("</inertial>").size();
  return kUrdfText.substr(a, b - a);
}

TEST(RobotModelErrors, ShippedFilesLoad) { EXPECT_EQ(load_error(kUrdfText, kYamlText), ""); }

TEST(RobotModelErrors, MissingInertialNamesLinkAndLine) {
  std::string path;
  const auto urdf = replace_once(kUrdfText, inertial_block("left_shank"), "");
  const auto e = load_error(urdf, kYamlText, &path);
  EXPECT_NE(e.find(path + colon_line(line_of(urdf, "<link name=\"left_shank\">"))),
            std::string::npos) << e;
  EXPECT_NE(e.find("'left_shank' has no <inertial>"), std::string::npos) << e;
  EXPECT_NE(e.find("add <inertial>"), std::string::npos) << e;
}

TEST(RobotModelErrors, ZeroMass) {
  const auto block = inertial_block("left_thigh");
  const auto bad = std::regex_replace(block, std::regex("<mass value=\"[^\"]*\"/>"), "<mass value=\"0\"/>");
  const auto e = load_error(replace_once(kUrdfText, block, bad), kYamlText);
  EXPECT_NE(e.find("'left_thigh' has mass 0"), std::string::npos) << e;
  EXPECT_NE(e.find("positive mass"), std::string::npos) << e;
}

TEST(RobotModelErrors, NegativeMass) {
  const auto block = inertial_block("head");
  const auto bad = std::regex_replace(block, std::regex("<mass value=\"[^\"]*\"/>"), "<mass value=\"-1.5\"/>");
  const auto e = load_error(replace_once(kUrdfText, block, bad), kYamlText);
  EXPECT_NE(e.find("'head' has mass -1.5"), std::string::npos) << e;
}

// Absurd magnitudes stop at the loader with the bound named (they used to reach ODE and abort in
// dxNormalize4, or give a CoM of inf).
TEST(RobotModelErrors, HugeMassInertiaOffsetsAndSizesNameTheBound) {
  struct Case {
    std::string urdf;
    const char* message;
  };
  const auto trunk = inertial_block("trunk");
  const Case cases[] = {
      {replace_once(kUrdfText, trunk,
                    std::regex_replace(trunk, std::regex("<mass value=\"[^\"]*\"/>"),
                                       "<mass value=\"1e308\"/>")),
       "'trunk' has mass 1e+308 kg (a humanoid's links are in (0, 200] kg)"},
      {replace_once(kUrdfText, trunk,
                    std::regex_replace(trunk, std::regex("ixx=\"[^\"]*\""), "ixx=\"1e300\"")),
       "'trunk' has an inertia entry 1e+300 kg m^2"},
      {replace_once(kUrdfText, "<origin xyz=\"0 0 -0.28\" rpy=\"0 0 0\"/>",
                    "<origin xyz=\"0 0 1e308\" rpy=\"0 0 0\"/>"),
       "joint 'left_knee' <origin> has an offset of 1e+308 m (offsets are within +-5 m)"},
      {replace_all(kUrdfText, "<box size=\"0.12 0.22 0.31\"/>", "<box size=\"0.12 1e308 0.31\"/>"),
       "'trunk' has a collision size of 1e+308 m (sizes are in (0, 5] m)"},
      {replace_all(kUrdfText, "<box size=\"0.12 0.22 0.31\"/>", "<box size=\"0.12 0 0.31\"/>"),
       "'trunk' has a collision size of 0 m"},
      {replace_all(kUrdfText, "<cylinder radius=\"0.04\" length=\"0.28\"/>",
                   "<cylinder radius=\"1e308\" length=\"0.28\"/>"),
       "has a collision size of 1e+308 m"},
      {replace_once(kUrdfText, "lower=\"0\" upper=\"2.5\"", "lower=\"-1e300\" upper=\"2.5\""),
       "joint 'left_knee' has a <limit> that is not finite"},
  };
  for (const Case& c : cases) {
    ASSERT_NE(c.urdf, kUrdfText) << c.message;
    const auto e = load_error(c.urdf, kYamlText);
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
}

// URDF as ROS users write it: <transmission> (whose <joint> names a joint, it is not one),
// <gazebo> and other extension elements are ignored, and errors still name the right line.
TEST(RobotModelErrors, TransmissionsAndGazeboTagsAreIgnored) {
  const std::string extensions =
      "  <transmission name=\"left_knee_trans\">\n"
      "    <type>transmission_interface/SimpleTransmission</type>\n"
      "    <joint name=\"left_knee\">\n"
      "      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>\n"
      "    </joint>\n"
      "    <actuator name=\"left_knee_motor\"><mechanicalReduction>1</mechanicalReduction></actuator>\n"
      "  </transmission>\n"
      "  <gazebo reference=\"left_foot\"><mu1>0.9</mu1></gazebo>\n"
      "  <gazebo><plugin name=\"x\" filename=\"libx.so\"><joint>left_knee</joint></plugin></gazebo>\n"
      "  <ros2_control name=\"r\" type=\"system\"><joint name=\"left_knee\"/></ros2_control>\n"
      "</robot>";
  const std::string urdf = replace_once(kUrdfText, "</robot>", extensions);
  EXPECT_EQ(load_error(urdf, kYamlText), "");
  // A real error after the extensions still points at its own line.
  const std::string broken = replace_once(urdf, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>");
  const auto e = load_error(broken, kYamlText);
  EXPECT_NE(e.find("has a zero axis"), std::string::npos) << e;
  EXPECT_EQ(e.find(":1: "), std::string::npos) << e;
}

TEST(RobotModelErrors, NonTreeTwoParents) {
  const std::string extra =
      "  <joint name=\"loop\" type=\"fixed\">\n    <parent link=\"trunk\"/>\n"
      "    <child link=\"left_shank\"/>\n  </joint>\n</robot>";
  const auto urdf = replace_once(kUrdfText, "</robot>", extra);
  const auto e = load_error(urdf, kYamlText);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<joint name=\"loop\""))), std::string::npos) << e;
  EXPECT_NE(e.find("not a tree"), std::string::npos) << e;
  EXPECT_NE(e.find("'left_knee'"), std::string::npos) << e;
}

TEST(RobotModelErrors, NonTreeTwoRoots) {
  const auto urdf = replace_once(kUrdfText, "</robot>", "  <link name=\"stray\"/>\n</robot>");
  const auto e = load_error(urdf, kYamlText);
  EXPECT_NE(e.find("2 root links"), std::string::npos) << e;
  EXPECT_NE(e.find("'stray'"), std::string::npos) << e;
}

TEST(RobotModelErrors, UnsupportedJointType) {
  const auto urdf = replace_once(kUrdfText, "<joint name=\"neck_yaw\" type=\"revolute\">",
                                 "<joint name=\"neck_yaw\" type=\"prismatic\">");
  const auto e = load_error(urdf, kYamlText);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<joint name=\"neck_yaw\""))), std::string::npos) << e;
  EXPECT_NE(e.find("'neck_yaw' has unsupported type 'prismatic'"), std::string::npos) << e;
}

TEST(RobotModelErrors, ConfigJointAbsentFromUrdf) {
  std::string ypath;
  const auto yaml = replace_once(kYamlText, "{name: neck_yaw,", "{name: neck_yawn,");
  const auto e = load_error(kUrdfText, yaml, nullptr, &ypath);
  EXPECT_NE(e.find(ypath + colon_line(line_of(yaml, "{name: neck_yawn,"))), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'neck_yawn' is not in"), std::string::npos) << e;
}

TEST(RobotModelErrors, UrdfJointWithoutServo) {
  const auto line_start = kYamlText.find("  - {name: head_pitch,");
  const auto line_end = kYamlText.find('\n', line_start);
  std::string yaml = kYamlText;
  yaml.erase(line_start, line_end - line_start + 1);
  std::string upath;
  const auto e = load_error(kUrdfText, yaml, &upath);
  EXPECT_NE(e.find(upath + colon_line(line_of(kUrdfText, "<joint name=\"head_pitch\""))),
            std::string::npos) << e;
  EXPECT_NE(e.find("'head_pitch' has no servo"), std::string::npos) << e;
}

TEST(RobotModelErrors, UnknownYamlKey) {
  const auto yaml = replace_once(kYamlText, "servo_rate_hz: 1000", "servo_rate_hz: 1000\nservo_rat_hz: 5");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("servo_rat_hz: unknown key"), std::string::npos) << e;
}

TEST(RobotModelErrors, UnknownNestedYamlKey) {
  const auto yaml = replace_once(kYamlText, "  kp_acc: 1.0", "  kp_acc: 1.0\n  kp_ac: 2.0");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("estimator.kp_ac: unknown key"), std::string::npos) << e;
}

TEST(RobotModelErrors, MissingYamlKey) {
  const auto yaml = replace_once(kYamlText, "supply_voltage_v: 12.0\n", "");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("supply_voltage_v: missing key"), std::string::npos) << e;
}

TEST(RobotModelErrors, BadYamlValue) {
  const auto yaml = replace_once(kYamlText, "servo_rate_hz: 1000", "servo_rate_hz: fast");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("servo_rate_hz: expected a number"), std::string::npos) << e;
}

TEST(RobotModelErrors, ThermalResumeMustBeBelowStop) {
  const auto yaml = replace_once(kYamlText, "resume_walking_c: 65.0", "resume_walking_c: 80.0");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("thermal.resume_walking_c: must be below stop_walking_c"), std::string::npos) << e;
  EXPECT_NE(e.find(colon_line(line_of(yaml, "resume_walking_c: 80.0"))), std::string::npos) << e;
}

TEST(RobotModelErrors, ThermalSectionIsOptional) {
  const auto start = kYamlText.find("\nthermal:");
  ASSERT_NE(start, std::string::npos);
  EXPECT_EQ(load_error(kUrdfText, kYamlText.substr(0, start + 1)), "");
}

TEST(RobotModelErrors, FaultLevelsAreChecked) {
  const auto yaml = replace_once(kYamlText, "supply_stop_v: 9.9", "supply_stop_v: 11.5");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("faults.supply_stop_v: must be below supply_warn_v"), std::string::npos) << e;
  EXPECT_NE(e.find(colon_line(line_of(yaml, "supply_stop_v: 11.5"))), std::string::npos) << e;
  const auto e2 = load_error(
      kUrdfText, replace_once(kYamlText, "imu_silent_stop_s: 0.1", "imu_silent_stop_s: 5"));
  EXPECT_NE(e2.find("faults.imu_silent_stop_s"), std::string::npos) << e2;
  const auto e3 = load_error(
      kUrdfText, replace_once(kYamlText, "imu_silent_stop_s: 0.1", "imu_silent_s: 0.1"));
  EXPECT_NE(e3.find("faults.imu_silent_s: unknown key"), std::string::npos) << e3;
}

// The sole frames are named in the robot config, not in code; a wrong name points at its key.
TEST(RobotModelErrors, SoleLinksComeFromTheConfig) {
  const auto yaml = replace_once(kYamlText, "  left: left_sole", "  left: left_foot_plate");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("soles.left: link 'left_foot_plate' is not in"), std::string::npos) << e;
  EXPECT_NE(e.find(colon_line(line_of(yaml, "left: left_foot_plate"))), std::string::npos) << e;
  // Renamed in both files, the robot loads: nothing in the code knows the name.
  const auto urdf = std::regex_replace(kUrdfText, std::regex("\"left_sole\""), "\"left_foot_plate\"");
  ASSERT_NE(urdf, kUrdfText);
  EXPECT_EQ(load_error(urdf, yaml), "");
  const auto missing = load_error(kUrdfText, replace_once(kYamlText, "soles:\n", "sole:\n"));
  EXPECT_NE(missing.find("sole: unknown key"), std::string::npos) << missing;
}

TEST(RobotModelErrors, ImuLinkErrorNamesItsLine) {
  const auto yaml = replace_once(kYamlText, "imu:\n  link: imu_link", "imu:\n  link: imu_board");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("imu.link: link 'imu_board' is not in"), std::string::npos) << e;
  EXPECT_NE(e.find(colon_line(line_of(yaml, "link: imu_board"))), std::string::npos) << e;
}

TEST(RobotModelErrors, DuplicateServoId) {
  const auto yaml = replace_once(kYamlText, "{id: 20,", "{id: 19,");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("servo ID 19 used twice"), std::string::npos) << e;
}

TEST(RobotModelErrors, EffortBeyondServos) {
  // One XM540-W270 on a knee whose URDF effort assumes two.
  const auto yaml = replace_once(kYamlText,
                                 "{id: 4, direction: 1, zero_offset_deg: 0.0},\n"
                                 "                                                            {id: 24, "
                                 "direction: -1, zero_offset_deg: 0.0}",
                                 "{id: 4, direction: 1, zero_offset_deg: 0.0}");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("'left_knee' effort limit 21.2 N m does not fit its servos"), std::string::npos) << e;
}

TEST(RobotModelErrors, YamlSyntaxError) {
  const auto yaml = replace_once(kYamlText, "supply_voltage_v: 12.0", "supply_voltage_v: [12.0");
  const auto e = load_error(kUrdfText, yaml);
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(RobotModelErrors, MissingFile) {
  try {
    (void)RobotModel::load("/nonexistent/robot.urdf", "/nonexistent/robot.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: cannot open"), std::string::npos);
  }
}

TEST(RobotModelErrors, MalformedXml) {
  // A mismatched end tag: the line of the element it does not close (tinyxml2's), not line 1.
  const auto urdf = replace_once(kUrdfText, "</inertial>", "</inertia>");
  const auto e = load_error(urdf, kYamlText);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<inertial>")) + ": the XML is malformed"),
            std::string::npos) << e;
  // Well-formed XML urdfdom refuses: the <robot> element's line.
  const auto no_name = replace_once(kUrdfText, "<robot name=\"capstep_teensize\">", "\n\n<robot>");
  const auto e2 = load_error(no_name, kYamlText);
  EXPECT_NE(e2.find(colon_line(line_of(no_name, "<robot>")) + ": urdfdom could not parse"),
            std::string::npos) << e2;
}

TEST(RobotModelErrors, WhatUrdfdomRefusesNamesTheElementsLineAndUrdfdomsMessage) {
  // urdfdom reports a bad value only on its console, naming the joint in brackets: the error
  // carries that message and the line of the joint it names.
  const auto at = kUrdfText.find("<joint name=\"left_knee\"");
  ASSERT_NE(at, std::string::npos);
  std::string urdf = kUrdfText;
  const auto axis = urdf.find("<axis xyz=\"", at);
  urdf.replace(axis, std::string("<axis xyz=\"").size(), "<axis xyz=\"zero ");
  const auto e = load_error(urdf, kYamlText);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<joint name=\"left_knee\"")) +
                   ": urdfdom could not parse the robot description: Malformed axis element for "
                   "joint [left_knee]"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace capstep::control
