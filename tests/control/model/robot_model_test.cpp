// The shipped model: structure, masses against the documented anthropometric figures, servo
// limits against the e-manual.
#include "control/model/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/kinematics/forward_kinematics.hpp"

namespace capstep::control {
namespace {

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";

TEST(RobotModel, LoadsShippedModel) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  EXPECT_EQ(m.dof(), 20u);
  EXPECT_EQ(m.link(0).name, "trunk");
  EXPECT_EQ(m.link_count(), 24u);  // 21 bodies + 2 soles + IMU frame
  for (std::size_t i = 1; i < m.link_count(); ++i) {
    EXPECT_LT(m.link(i).parent, static_cast<int>(i)) << m.link(i).name;
  }
  for (std::size_t j = 0; j < m.dof(); ++j) {
    EXPECT_EQ(m.joint(j).type, JointType::revolute);
    EXPECT_EQ(m.joint(j).q_index, static_cast<int>(j));
    EXPECT_EQ(m.joint(j).name, m.config().joints[j].name);
  }
  EXPECT_EQ(m.link(static_cast<std::size_t>(m.sole_link(Foot::left))).name, "left_sole");
  EXPECT_EQ(m.link(static_cast<std::size_t>(m.imu().link)).name, "imu_link");
  EXPECT_DOUBLE_EQ(m.config().servo_rate_hz, 1000.0);
  const auto& leg = m.leg_joints(Foot::right);
  EXPECT_EQ(m.joint(static_cast<std::size_t>(leg[0])).name, "right_hip_yaw");
  EXPECT_EQ(m.joint(static_cast<std::size_t>(leg[5])).name, "right_ankle_roll");
}

TEST(RobotModel, MassAndZeroPoseComMatchDocumentedFigures) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  // docs/model.md / models/generate_teensize.py --summary.
  EXPECT_NEAR(m.total_mass(), 13.5, 1e-9);
  KinematicsData d(m);
  RobotState s(m);
  forward_kinematics(m, d, s.q);
  const Eigen::Vector3d com = center_of_mass(m, d);
  EXPECT_NEAR(com.x(), 0.000580000, 1e-9);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);
  EXPECT_NEAR(com.z(), -0.010516900, 1e-9);
  const auto sole = d.X_trunk_link[static_cast<std::size_t>(m.sole_link(Foot::left))].p;
  EXPECT_NEAR(com.z() - sole.z(), 0.654483100, 1e-9);
  // Winter (2009) Table 4.1: thigh segment = hip roll bracket + thigh link = 10.0 % of body mass.
  const double thigh = m.link(m.link_index("left_hip_roll_link")).mass +
                       m.link(m.link_index("left_thigh")).mass;
  EXPECT_NEAR(thigh / m.total_mass(), 0.100, 1e-12);
  EXPECT_NEAR(m.link(m.link_index("left_shank")).mass / m.total_mass(), 0.0465, 1e-12);
}

TEST(RobotModel, ServoLimitsFollowTheEManual) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  const double rpm = 2.0 * std::numbers::pi / 60.0;
  const Joint& knee = m.joint(m.joint_index("left_knee"));
  EXPECT_EQ(knee.servo.model, ServoModel::xm540_w270);
  EXPECT_EQ(knee.servo.count, 2u);  // two XM540-W270 in parallel
  EXPECT_NEAR(knee.effort_nm, 2 * 10.6, 1e-9);
  EXPECT_NEAR(knee.velocity_rad_s, 30 * rpm, 1e-6);
  const Joint& hip = m.joint(m.joint_index("left_hip_pitch"));
  EXPECT_EQ(hip.servo.model, ServoModel::mx106_2);
  EXPECT_EQ(hip.servo.count, 2u);  // two MX-106(2.0) in parallel
  EXPECT_NEAR(hip.effort_nm, 2 * 8.4, 1e-9);
  EXPECT_NEAR(hip.velocity_rad_s, 45 * rpm, 1e-6);
  const Joint& elbow = m.joint(m.joint_index("left_elbow"));
  EXPECT_EQ(elbow.servo.model, ServoModel::mx64_2);
  EXPECT_NEAR(elbow.effort_nm, 6.0, 1e-9);
  EXPECT_NEAR(elbow.servo.no_load_speed_rad_s, 63 * rpm, 1e-9);
  const ServoRating r = servo_rating(ServoModel::mx106_2, 14.8);
  EXPECT_NEAR(r.stall_torque_nm, 10.0, 1e-12);
  EXPECT_NEAR(r.no_load_speed_rad_s, 55 * rpm, 1e-12);
  // XM540-W270 (e-manual): 10.6 N m and 30 rev/min at 12 V, 12.9 N m and 37 rev/min at 14.8 V.
  const ServoRating x = servo_rating(ServoModel::xm540_w270, 12.0);
  EXPECT_NEAR(x.stall_torque_nm, 10.6, 1e-12);
  EXPECT_NEAR(x.no_load_speed_rad_s, 30 * rpm, 1e-12);
  EXPECT_NEAR(servo_rating(ServoModel::xm540_w270, 14.8).stall_torque_nm, 12.9, 1e-12);
  EXPECT_STREQ(servo_model_name(ServoModel::xm540_w270), "XM540-W270");
}

TEST(RobotModel, StandingPoseFromConfig) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  const JointVector q = standing_pose(m);
  EXPECT_NEAR(q[static_cast<Eigen::Index>(m.joint_index("left_knee"))], 40.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(q[static_cast<Eigen::Index>(m.joint_index("neck_yaw"))], 0.0);
}

}  // namespace
}  // namespace capstep::control
