// The loop's start-up and shutdown states on the real controller (RobotCycle), cycle by cycle:
// the stand-up is a bounded move from the measured pose to the standing pose, the controller's
// command is untouched while it runs, the shutdown stands, sits down on a bounded move and only
// then switches torque off, and a torque-off request ends it at once from any state.
#include "tools/process/lifecycle.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/balance/balance_config.hpp"

namespace capstep::tools {
namespace {

const std::string kSource = CAPSTEP_SOURCE_DIR;

const control::RobotModel& robot() {
  static const control::RobotModel m =
      control::RobotModel::load(kSource + "/models/teensize.urdf", kSource + "/config/robot.yaml");
  return m;
}

struct Rig {
  control::RobotCycle cycle{robot(), control::load_balance_config(kSource + "/config/balance.yaml")};
  LifecycleConfig config;
  SensorFrame frame;
  ActuatorCommand command;
  double t = 0.0;
  static constexpr double kDt = 0.001;

  Rig() {
    config.limits = {0.6, 2.0};
    config.dof = robot().dof();
    config.standing_q_rad = robot().standing_pose();
    config.crouch_q_rad = robot().standing_pose();
    config.crouch_q_rad[robot().joint_index("left_knee")] = 80.0 * M_PI / 180.0;
    config.stand_s = 0.5;
    frame.joint_count = static_cast<std::uint32_t>(robot().dof());
    frame.imu.valid = true;
    frame.imu.stale = false;
    frame.imu.acc_in_imu_m_s2 = {0.0, 0.0, 9.81};
  }
  /// One cycle: the controller, then the lifecycle; the robot follows its goals exactly.
  void step(Lifecycle& life) {
    frame.stamp_ns = static_cast<std::int64_t>(t * 1e9);
    cycle.update(frame, command);
    life.apply(t, frame, cycle, command);
    for (std::size_t j = 0; j < robot().dof(); ++j) frame.q_rad[j] = command.q_goal_rad[j];
    t += kDt;
  }
};

TEST(Lifecycle, StandsUpOnABoundedMoveThenHandsOverToTheController) {
  Rig rig;
  const std::size_t knee = robot().joint_index("left_knee");
  rig.frame.q_rad = rig.config.crouch_q_rad;  // lying in the crouch when torque went on
  Lifecycle life(rig.config);
  EXPECT_EQ(life.state(), RobotState::standing_up);
  double prev = rig.frame.q_rad[knee], max_v = 0.0;
  int cycles = 0;
  while (life.state() == RobotState::standing_up && cycles < 20000) {
    rig.step(life);
    EXPECT_TRUE(rig.command.torque_enable);
    max_v = std::max(max_v, std::abs(rig.command.q_goal_rad[knee] - prev) / Rig::kDt);
    prev = rig.command.q_goal_rad[knee];
    ++cycles;
  }
  EXPECT_EQ(life.state(), RobotState::running);
  EXPECT_LE(max_v, 0.6 + 1e-6) << "no joint faster than the bound";
  EXPECT_GT(max_v, 0.5) << "the move did happen";
  const double way = 40.0 * M_PI / 180.0;
  EXPECT_NEAR(cycles * Rig::kDt, way / 0.6 + 0.6 / 2.0, 0.01);  // the trapezoid's duration
  EXPECT_NEAR(prev, robot().standing_pose()[knee], 1e-9);
  EXPECT_TRUE(life.controller_runs());
  // Running: the controller's command goes out unchanged.
  ActuatorCommand own;
  rig.frame.stamp_ns = static_cast<std::int64_t>(rig.t * 1e9);
  rig.cycle.update(rig.frame, own);
  rig.command = own;
  life.apply(rig.t, rig.frame, rig.cycle, rig.command);
  for (std::size_t j = 0; j < robot().dof(); ++j) EXPECT_EQ(rig.command.q_goal_rad[j], own.q_goal_rad[j]);
}

TEST(Lifecycle, ShutdownStandsThenSitsDownThenTorqueOff) {
  Rig rig;
  const std::size_t knee = robot().joint_index("left_knee");
  rig.frame.q_rad = robot().standing_pose();
  Lifecycle life(rig.config);
  while (life.state() == RobotState::standing_up) rig.step(life);
  for (int k = 0; k < 100; ++k) rig.step(life);
  life.request_shutdown();
  rig.step(life);
  EXPECT_EQ(life.state(), RobotState::standing) << "not walking: no step to finish";
  const double stand_from = rig.t;
  while (life.state() == RobotState::standing) {
    EXPECT_TRUE(rig.command.torque_enable);
    rig.step(life);
  }
  EXPECT_NEAR(rig.t - stand_from, rig.config.stand_s, 0.01);
  ASSERT_EQ(life.state(), RobotState::sitting_down);
  double prev = rig.command.q_goal_rad[knee], max_v = 0.0;
  while (life.state() == RobotState::sitting_down) {
    EXPECT_TRUE(rig.command.torque_enable) << "torque stays on until the crouch";
    rig.step(life);
    max_v = std::max(max_v, std::abs(rig.command.q_goal_rad[knee] - prev) / Rig::kDt);
    prev = rig.command.q_goal_rad[knee];
  }
  EXPECT_LE(max_v, 0.6 + 1e-6);
  ASSERT_EQ(life.state(), RobotState::torque_off);
  EXPECT_NEAR(prev, 80.0 * M_PI / 180.0, 1e-3) << "at the crouch when torque goes off";
  int off = 0;
  while (life.state() == RobotState::torque_off) {
    rig.step(life);
    EXPECT_FALSE(rig.command.torque_enable);
    EXPECT_NEAR(rig.command.q_goal_rad[knee], 80.0 * M_PI / 180.0, 1e-3);
    ++off;
  }
  EXPECT_EQ(off, static_cast<int>(rig.config.torque_off_cycles));
  EXPECT_EQ(life.state(), RobotState::done);
  rig.step(life);
  EXPECT_FALSE(rig.command.torque_enable);
}

TEST(Lifecycle, ShutdownWhileSteppingFinishesTheStepFirst) {
  Rig rig;
  rig.frame.q_rad = robot().standing_pose();
  Lifecycle life(rig.config);
  while (life.state() == RobotState::standing_up) rig.step(life);
  rig.cycle.set_walking(true);
  for (int k = 0; k < 200; ++k) rig.step(life);
  ASSERT_TRUE(rig.cycle.walking());
  life.request_shutdown();
  rig.step(life);
  EXPECT_EQ(life.state(), RobotState::finishing_step);
  int cycles = 0;
  while (life.state() == RobotState::finishing_step && cycles < 5000) {
    EXPECT_TRUE(rig.cycle.walking());
    rig.step(life);
    ++cycles;
  }
  EXPECT_EQ(life.state(), RobotState::standing);
  EXPECT_NE(rig.cycle.record().flags & control::kCycleExchanged, 0) << "stopped at an exchange";
  rig.step(life);
  EXPECT_FALSE(rig.cycle.walking());
}

TEST(Lifecycle, TorqueOffRequestEndsAtOnceFromAnyState) {
  Rig rig;
  rig.frame.q_rad = rig.config.crouch_q_rad;
  Lifecycle life(rig.config);
  for (int k = 0; k < 50; ++k) rig.step(life);
  ASSERT_EQ(life.state(), RobotState::standing_up);
  life.request_torque_off();
  rig.step(life);
  EXPECT_EQ(life.state(), RobotState::torque_off);
  EXPECT_FALSE(rig.command.torque_enable);
}

}  // namespace
}  // namespace capstep::tools
