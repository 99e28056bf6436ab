// The motion file loader against the shipped model: a good file loads with the defaults from the
// joint limits; each kind of bad input is an error naming the file, the line, the key and the fix;
// and every shipped motion in motions/ loads.
#include "control/motion/motion_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace capstep::control {
namespace {

const RobotModel& model() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

std::string error_of(const std::string& text) {
  try {
    motion_from_string(model(), text, "motions/test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MotionFile, LoadsKeyframesWithDefaultsFromTheJointLimits) {
  const Motion m = motion_from_string(model(),
                                      "description: test\n"
                                      "bounds:\n"
                                      "  joints:\n"
                                      "    left_knee: {velocity_rad_s: 2.0}\n"
                                      "keyframes:\n"
                                      "  - duration_s: 1.0\n"
                                      "    stiffness: {all: 0.5, left_knee: 1.0}\n"
                                      "    joints_deg: {left_knee: 90, right_knee: 45}\n"
                                      "  - fastest: true\n"
                                      "    hold_s: 0.5\n"
                                      "    joints_deg: {}\n",
                                      "motions/test.yaml");
  EXPECT_EQ(m.name, "test");
  ASSERT_EQ(m.keyframes.size(), 2U);
  const auto knee = static_cast<std::size_t>(model().find_joint("left_knee"));
  const auto other = static_cast<std::size_t>(model().find_joint("right_knee"));
  const auto hip = static_cast<std::size_t>(model().find_joint("left_hip_yaw"));
  EXPECT_DOUBLE_EQ(m.max_velocity_rad_s[knee], 2.0);
  EXPECT_DOUBLE_EQ(m.max_velocity_rad_s[hip], model().joint(hip).velocity_rad_s);
  EXPECT_DOUBLE_EQ(m.max_acceleration_rad_s2[hip],
                   model().joint(hip).velocity_rad_s / kDefaultTimeToFullSpeedS);
  const Keyframe& k = m.keyframes[0];
  EXPECT_NEAR(k.q_rad[knee], 3.14159265358979 / 2, 1e-12);
  EXPECT_TRUE(k.sets_q[other]);
  EXPECT_FALSE(k.sets_q[hip]);
  EXPECT_DOUBLE_EQ(k.stiffness[knee], 1.0);
  EXPECT_DOUBLE_EQ(k.stiffness[hip], 0.5);
  EXPECT_EQ(k.line, 6);
  EXPECT_LE(m.keyframes[1].duration_s, 0.0);
  EXPECT_DOUBLE_EQ(m.keyframes[1].hold_s, 0.5);
}

TEST(MotionFile, BadInputNamesFileLineKeyAndFix) {
  const std::string head = "keyframes:\n  - duration_s: 1.0\n    joints_deg: ";
  EXPECT_EQ(error_of(head + "{left_knee: 90, lefft_knee: 10}\n"),
            "motions/test.yaml:3: keyframes[0].joints_deg.lefft_knee: the model has no actuated "
            "joint 'lefft_knee'; use a joint name of config/robot.yaml (`joints:`)");
  const std::string e = error_of(head + "{left_knee: 170}\n");
  EXPECT_NE(e.find("motions/test.yaml:3: keyframes[0].joints_deg.left_knee: value 170 out of "
                   "range"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of(head + "{left_knee: 10, left_knee: 20}\n").find("duplicate key"),
            std::string::npos);
  EXPECT_NE(error_of("keyframes:\n  - joints_deg: {left_knee: 10}\n").find("no timing"),
            std::string::npos);
  EXPECT_NE(error_of("keyframes:\n  - {fastest: true, duration_s: 1, joints_deg: {}}\n")
                .find("both duration_s and fastest"),
            std::string::npos);
  EXPECT_NE(error_of("keyframes:\n  - {fastest: true, speed: 1, joints_deg: {left_knee: 1}}\n")
                .find("motions/test.yaml:2: keyframes[0].speed: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("keyframes:\n  - {fastest: true}\n").find("keyframes[0].joints_deg: missing"),
            std::string::npos);
  EXPECT_NE(error_of("keyframes: []\n").find("keyframes: expected a non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of("bounds: {all: {velocity_rad_s: 50}}\nkeyframes:\n  - {fastest: true, "
                     "joints_deg: {left_knee: 1}}\n")
                .find("motions/test.yaml:1: bounds.all.velocity_rad_s: value 50 out of range"),
            std::string::npos)
      << "a velocity bound above the joint's limit";
  EXPECT_NE(error_of(head + "{left_knee: 10}\n    stiffness: 1.5\n")
                .find("keyframes[0].stiffness: value 1.5 out of range"),
            std::string::npos);
  EXPECT_NE(error_of("").find("motions/test.yaml: empty config"), std::string::npos);
}

TEST(MotionFile, EveryShippedMotionLoads) {
  int n = 0;
  for (const auto& f :
       std::filesystem::directory_iterator(std::string(CAPSTEP_SOURCE_DIR) + "/motions")) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_motion(model(), f.path().string())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

}  // namespace
}  // namespace capstep::control
