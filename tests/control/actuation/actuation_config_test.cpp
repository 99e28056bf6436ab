// config/actuation.yaml: the shipped file loads and resolves per joint; every kind of mistake is an
// error naming the file, the line and the key.
#include "control/actuation/actuation_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace capstep::control {
namespace {

const std::string kRepoConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/actuation.yaml";

const RobotModel& robot() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

std::string repo_text() {
  std::ifstream in(kRepoConfig);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = repo_text();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

// Line (1-based) of the first occurrence of `text` in the repository config.
int line_of(const std::string& text) {
  const std::string s = repo_text();
  const auto pos = s.find(text);
  EXPECT_NE(pos, std::string::npos) << text;
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(pos), '\n'));
}

void expect_error(const std::string& text, const std::string& needle, int line = 0) {
  try {
    parse_actuation_config(text, "test.yaml", robot());
    ADD_FAILURE() << "accepted, expected " << needle;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.rfind("test.yaml:", 0), 0u) << what;
    if (line > 0) {
      EXPECT_EQ(what.rfind("test.yaml:" + std::to_string(line) + ":", 0), 0u) << what;
    }
    EXPECT_NE(what.find("; "), std::string::npos) << "no fix in: " << what;
  }
}

TEST(ActuationConfig, RepositoryConfigLoadsAndResolvesPerJoint) {
  const RobotModel& m = robot();
  const ActuationConfig c = load_actuation_config(kRepoConfig, m);
  EXPECT_EQ(c.mode, ActuationMode::position_substitution);
  EXPECT_EQ(c.dof, m.dof());
  EXPECT_DOUBLE_EQ(c.gravity_scale, 1.0);
  EXPECT_DOUBLE_EQ(c.single_support_share, 0.9);
  EXPECT_DOUBLE_EQ(c.stance_stiff_within_m, 0.0);  // off
  for (std::size_t j = 0; j < m.dof(); ++j) {
    const ServoModel model = m.joint(j).servo.model;
    const bool mx64 = model == ServoModel::mx64_2;
    // The nominal gains the drivers and the simulator use (config/sim.yaml): 6000 for the legs'
    // MX-106 and the knees' XM540-W270, the default 850 for the MX-64.
    EXPECT_DOUBLE_EQ(c.joints[j].position_p_gain, mx64 ? 850.0 : 6000.0) << m.joint(j).name;
    EXPECT_DOUBLE_EQ(c.joints[j].stall_current_a,
                     mx64 ? 4.1 : model == ServoModel::xm540_w270 ? 4.4 : 5.2);
    EXPECT_FALSE(c.joints[j].feed_forward);  // shipped off (config/actuation.yaml says why)
  }
}

TEST(ActuationConfig, JointOverridesApplyToThatJointOnly) {
  const RobotModel& m = robot();
  const ActuationConfig c = parse_actuation_config(
      replaced("joints: {}",
               "joints:\n  left_ankle_roll: {stance: 0.3, feed_forward: true}\n"
               "  head_pitch: {position_p_gain: 400}"),
      "t.yaml", m);
  const std::size_t ankle = m.joint_index("left_ankle_roll");
  const std::size_t head = m.joint_index("head_pitch");
  for (std::size_t j = 0; j < m.dof(); ++j) {
    const JointActuation& a = c.joints[j];
    EXPECT_DOUBLE_EQ(a.stiffness[static_cast<std::size_t>(ActuationRole::stance)],
                     j == ankle ? 0.3 : 1.0);
    EXPECT_EQ(a.feed_forward, j == ankle);
    EXPECT_DOUBLE_EQ(a.stiffness[static_cast<std::size_t>(ActuationRole::swing)], 1.0);
    EXPECT_DOUBLE_EQ(a.position_p_gain, j == head                                      ? 400.0
                                        : m.joint(j).servo.model == ServoModel::mx64_2 ? 850.0
                                                                                       : 6000.0);
  }
  const ActuationConfig g = parse_actuation_config(
      replaced("mode: position_substitution", "mode: goal_current"), "t.yaml", m);
  EXPECT_EQ(g.mode, ActuationMode::goal_current);
}

TEST(ActuationConfig, ErrorsNameFileLineKeyAndFix) {
  expect_error(replaced("gravity_scale: 1.0", "gravity_scale: 1.0\ngravity_scal: 1.0"),
               "gravity_scal: unknown key", line_of("gravity_scale: 1.0") + 1);
  expect_error(replaced("gravity_scale: 1.0 ", "#"), "gravity_scale: missing key");
  expect_error(replaced("gravity_scale: 1.0", "gravity_scale: heavy"),
               "gravity_scale: expected a number", line_of("gravity_scale: 1.0"));
  expect_error(replaced("gravity_scale: 1.0", "gravity_scale: [1]"), "expected a number");
  expect_error(replaced("gravity_scale: 1.0", "gravity_scale: 3.0"), "out of range");
  expect_error(replaced("single_support_share: 0.9", "single_support_share: 0.5"),
               "single_support_share: 0.5 leaves no double support");
  expect_error(replaced("stance_stiff_within_m: 0.0", "stance_stiff_within_m: 0.9"),
               "stance_stiff_within_m: value 0.9 out of range");
  expect_error(replaced("mode: position_substitution", "mode: torque"), "mode: unknown mode");
  expect_error(replaced("stance: 1.0, swing: 1.0, double_support: 1.0,\n               feed_forward: false}\n  MX-64",
                        "stance: 1.7, swing: 1.0, double_support: 1.0,\n               feed_forward: false}\n  MX-64"),
               "servo_models.MX-106-2.0.stance: value 1.7 out of range");
  expect_error(replaced("position_p_gain: 6000", "position_p_gain: 60000"),
               "servo_models.MX-106-2.0.position_p_gain: value 60000 out of range");
  expect_error(replaced("position_p_gain: 6000", "position_p_gain: 600.5"), "not a whole number");
  expect_error(replaced("feed_forward: false}\n  MX-64", "feed_forward: maybe}\n  MX-64"),
               "servo_models.MX-106-2.0.feed_forward: expected true or false");
  expect_error(replaced("position_p_gain: 6000, ", ""),
               "servo_models.MX-106-2.0.position_p_gain: missing key");
  expect_error(replaced("MX-64-2.0:  {", "MX-65-2.0:  {"), "servo_models.MX-65-2.0: unknown servo");
  expect_error(replaced("  MX-64-2.0:  {position_p_gain: 850, stall_current_a: 4.1, stand: 1.0, "
                        "stance: 1.0, swing: 1.0, double_support: 1.0,\n               feed_forward: false}\n",
                        ""),
               "servo_models.MX-64-2.0: missing (joint 'left_shoulder_pitch' uses it)");
  expect_error(replaced("joints: {}", "joints:\n  left_ankel_roll: {stance: 0.3}"),
               "joints.left_ankel_roll: no actuated joint of that name", line_of("joints: {}") + 1);
  expect_error(replaced("double_support: 1.0,\n               feed_forward: false}\n  MX-64",
                        "\n               feed_forward: false}\n  MX-64"),
               "servo_models.MX-106-2.0.double_support: missing key");
  expect_error(replaced("joints: {}", "joints:\n  left_ankle_roll: {stiffness: 0.3}"),
               "joints.left_ankle_roll.stiffness: unknown key");
  expect_error(replaced("joints: {}", "joints:\n  left_ankle_roll: {swing: -0.1}"),
               "joints.left_ankle_roll.swing: value -0.1 out of range");
  expect_error(replaced("joints: {}", "joints:\n  left_ankle_roll: {}"), "no settings");
  expect_error(replaced("joints: {}", "joints: [1, 2]"), "joints: expected a mapping");
  expect_error(replaced("joints: {}", "joints: {a: [}"), "YAML syntax error");
}

TEST(ActuationConfig, MissingFileAndEmptyTextAreErrors) {
  EXPECT_THROW(load_actuation_config("/nonexistent/actuation.yaml", robot()), std::runtime_error);
  EXPECT_THROW(parse_actuation_config("", "t.yaml", robot()), std::runtime_error);
}

}  // namespace
}  // namespace capstep::control
