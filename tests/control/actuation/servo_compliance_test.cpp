// The servo model in control terms against the firmware's chain of units (ticks, KpP = P/128, PWM
// 885 = 100 %), the substitution round trip, the offset clamp, the limp floor and the goal current.
#include "control/actuation/servo_compliance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace capstep::control {
namespace {

ServoSpec mx106(std::uint32_t count) {
  ServoSpec s;
  s.model = ServoModel::mx106_2;
  s.count = count;
  s.stall_torque_nm = 8.4;
  s.no_load_speed_rad_s = 4.71;
  s.ticks_per_rev = 4096.0;
  return s;
}

// The firmware's P term step by step: error in ticks, PWM units, duty clamped to 100 %, torque.
double firmware_torque(double p_gain, std::uint32_t count, double error_rad) {
  const double e_ticks = error_rad * 4096.0 / (2.0 * std::numbers::pi);
  const double pwm = std::clamp(p_gain / 128.0 * e_ticks, -885.0, 885.0);
  return pwm / 885.0 * 8.4 * count;
}

TEST(ServoCompliance, StiffnessFollowsTheControlTableUnits) {
  // The figures quoted in config/sim.yaml and docs: one MX-106 at 12 V.
  EXPECT_NEAR(servo_position_stiffness_nm_rad(850, 4096, 8.4, 1), 41.09, 0.01);
  EXPECT_NEAR(servo_position_stiffness_nm_rad(6000, 4096, 8.4, 1), 290.04, 0.01);
  EXPECT_NEAR(servo_position_stiffness_nm_rad(6000, 4096, 8.4, 2), 2 * 290.04, 0.02);
  EXPECT_NEAR(servo_position_stiffness_nm_rad(850, 4096, 8.4, 1, 14.8 / 12.0), 41.09 * 14.8 / 12,
              0.01);
  for (const std::uint32_t count : {1u, 2u}) {
    const ServoJointParams p = make_servo_joint_params(mx106(count), 6000, 5.2);
    EXPECT_DOUBLE_EQ(p.torque_limit_nm, 8.4 * count);
    for (const double s : {1.0, 0.5, 0.137, 0.02}) {
      for (const double e : {1e-4, -3e-3, 0.01, -0.2, 0.5}) {
        const double p_eff = std::round(s * 6000);
        EXPECT_NEAR(servo_torque_nm(p, s, 0.3 + e, 0.3), firmware_torque(p_eff, count, e), 1e-9)
            << "s " << s << " e " << e;
      }
    }
  }
}

TEST(ServoCompliance, EffectiveStiffnessRoundsTheGainLikeTheDriver) {
  const ServoJointParams p = make_servo_joint_params(mx106(1), 850, 5.2);
  EXPECT_DOUBLE_EQ(effective_stiffness(p, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(effective_stiffness(p, 0.3), 255.0 / 850.0);
  EXPECT_DOUBLE_EQ(effective_stiffness(p, 0.0011), 1.0 / 850.0);
  EXPECT_DOUBLE_EQ(effective_stiffness(p, 1.5), 1.0);
  EXPECT_DOUBLE_EQ(effective_stiffness(p, -0.5), 0.0);
}

// The substituted goal makes the servo produce tau_ff at q = q_ref, at any stiffness above the
// floor.
TEST(ServoCompliance, SubstitutionProducesTheFeedForwardAtTheReference) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::uint32_t count : {1u, 2u}) {
    const ServoJointParams p = make_servo_joint_params(mx106(count), 6000, 5.2);
    for (int i = 0; i < 1000; ++i) {
      const double s = 0.05 + 0.95 * std::abs(u(rng));
      const double q_ref = u(rng);
      const double tau = 0.99 * p.torque_limit_nm * u(rng);
      const double q_goal = substituted_goal_rad(p, q_ref, tau, s, 0.02);
      EXPECT_NEAR(servo_torque_nm(p, s, q_goal, q_ref), tau, 1e-9);
      // A push that moves the joint by dq away from q_ref meets only the compliant stiffness.
      const double dq = 0.01 * u(rng);
      const double expected = std::clamp(tau - effective_stiffness(p, s) * p.stiffness_nm_rad * dq,
                                         -p.torque_limit_nm, p.torque_limit_nm);
      EXPECT_NEAR(servo_torque_nm(p, s, q_goal, q_ref + dq), expected, 1e-9);
    }
  }
}

TEST(ServoCompliance, OffsetIsClampedToWhatTheServoCanProduce) {
  const ServoJointParams p = make_servo_joint_params(mx106(2), 6000, 5.2);
  const double s = 0.1;
  const double k = effective_stiffness(p, s) * p.stiffness_nm_rad;
  EXPECT_NEAR(substituted_goal_rad(p, 0.2, 100.0, s, 0.02), 0.2 + 16.8 / k, 1e-12);
  EXPECT_NEAR(substituted_goal_rad(p, 0.2, -100.0, s, 0.02), 0.2 - 16.8 / k, 1e-12);
  EXPECT_NEAR(servo_torque_nm(p, s, substituted_goal_rad(p, 0.2, 100.0, s, 0.02), 0.2), 16.8, 1e-9);
}

TEST(ServoCompliance, BelowTheFloorTheServoIsLimpAndNotSubstituted) {
  const ServoJointParams p = make_servo_joint_params(mx106(1), 850, 5.2);
  EXPECT_EQ(substituted_goal_rad(p, 0.4, 3.0, 0.01, 0.02), 0.4);
  EXPECT_EQ(substituted_goal_rad(p, 0.4, 3.0, 0.0, 0.02), 0.4);
  EXPECT_NE(substituted_goal_rad(p, 0.4, 3.0, 0.03, 0.02), 0.4);
  // Rounded P decides: 0.0195 * 850 = 16.6 -> 17 -> 0.02 effective, not limp.
  EXPECT_NE(substituted_goal_rad(p, 0.4, 3.0, 0.0195, 0.02), 0.4);
}

TEST(ServoCompliance, GoalCurrentIsTheTorqueBudgetThroughTheTorqueConstant) {
  const ServoJointParams one = make_servo_joint_params(mx106(1), 850, 5.2);
  EXPECT_DOUBLE_EQ(one.torque_constant_nm_a, 8.4 / 5.2);
  EXPECT_NEAR(goal_current_a(one, 2.0, 0.5), 2.5 / (8.4 / 5.2), 1e-12);
  EXPECT_NEAR(goal_current_a(one, -2.0, 0.5), 2.5 / (8.4 / 5.2), 1e-12);
  EXPECT_NEAR(goal_current_a(one, 0.0, 0.5), 0.5 / (8.4 / 5.2), 1e-12);
  EXPECT_DOUBLE_EQ(goal_current_a(one, 50.0, 0.5), 5.2);  // no more than the stall current
  // Two servos share the joint torque: each gets half the budget.
  const ServoJointParams two = make_servo_joint_params(mx106(2), 850, 5.2);
  EXPECT_NEAR(goal_current_a(two, 6.0, 1.0), 7.0 / 2.0 / (8.4 / 5.2), 1e-12);
}

}  // namespace
}  // namespace capstep::control
