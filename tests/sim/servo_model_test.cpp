// The MX(2.0) servo model: first-order step response, torque and speed saturation reaching the
// physics, the thermal model's closed form, overheating shutdown, quantisation, command delay.
#include "sim/servo_model.hpp"

#include "sim/simulation.hpp"
#include "tests/sim/test_robots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capstep::sim {
namespace {

constexpr double kRadPerTick = 2.0 * std::numbers::pi / 4096.0;

SimConfig rig_config(Actuation a, double gravity) {
  SimConfig c;
  c.physics.actuation = a;
  c.physics.solver = Solver::dworldstep;
  c.physics.gravity_m_s2 = gravity;
  c.noise = false;
  return c;
}

ActuatorCommand goal(double q) {
  ActuatorCommand cmd{};
  cmd.joint_count = 1;
  cmd.q_goal_rad[0] = q;
  cmd.stiffness[0] = 1.0;
  cmd.torque_enable = true;
  return cmd;
}

TEST(ServoModel, StepResponseFollowsTheFirstOrderReference) {
  // A light link on the default MX-106 at P = 850: I q'' = K (q_goal - q) - b q'. With I*K << b^2
  // the slow pole -1/tau dominates (the other is ~35x faster); tau from the exact root of
  // I s^2 + b s + K. (h*b/I = 0.9 < 2 keeps the explicit back-EMF damping stable.)
  const double m = 0.5, l = 0.06, rg = 0.02;
  const double I = m * (rg * rg + l * l);
  const ServoParams p = make_servo_params(ServoSpec{}, ServoConfig{}, PidGainsTicks{});
  const double K = servo_stiffness_nm_rad(p, 12.0);
  const double b = p.damping_nm_s_rad;
  EXPECT_NEAR(K, 8.4 * (850.0 / 128.0) / (885.0 * kRadPerTick), 1e-9);
  const double tau = 2.0 * I / (b - std::sqrt(b * b - 4.0 * I * K));
  for (const Actuation a : {Actuation::explicit_torque, Actuation::implicit_motor}) {
    Simulation sim(testing::pendulum_rig(m, l, rg), rig_config(a, 0.0));
    const double q_goal = 65 * kRadPerTick;  // a whole number of ticks, unsaturated PWM
    sim.set_command(goal(q_goal));
    double worst = 0.0;
    for (int k = 1; k <= 300; ++k) {
      sim.step();
      const double ref = q_goal * (1.0 - std::exp(-sim.time_s() / tau));
      worst = std::max(worst, std::abs(sim.world().joint_angle(0) - ref));
    }
    // Within 3 encoder ticks of the reference over the whole response (the P term acts on
    // whole ticks, so the response dithers by about one tick around the continuous curve).
    EXPECT_LT(worst, 3 * kRadPerTick) << to_string(a);
    EXPECT_NEAR(sim.world().joint_angle(0), q_goal, 1.5 * kRadPerTick) << to_string(a);
  }
}

// A swing foot in the air: 0.15 kg with ~3e-4 kg*m^2 about its ankle on an MX-106 at the legs'
// P = 6000, explicit torque at 1 ms. Alone, h b / I = 5.5 > 2 and the explicit back-EMF damping
// is unstable: the foot never settles on its goal. With the motor's reflected rotor inertia
// (model adapter: 4.1e-3 kg*m^2) the same step settles, as on the real servo.
TEST(ServoModel, LightLinkSettlesOnlyWithTheReflectedRotorInertia) {
  const double m = 0.15, l = 0.04, rg = 0.025;
  for (const double J : {0.0, 0.8e-7 * 225.0 * 225.0}) {
    RobotDescription rig = testing::pendulum_rig(m, l, rg);
    rig.joints[0].servo.reflected_inertia_kg_m2 = J;
    SimConfig c = rig_config(Actuation::explicit_torque, 9.81);
    c.servo.gains.p = 6000;
    Simulation sim(rig, c);
    const double q_goal = 0.2;
    sim.set_command(goal(q_goal));
    double late_error = 0.0;
    for (int k = 1; k <= 600; ++k) {
      sim.step();
      if (k > 300) late_error = std::max(late_error, std::abs(sim.world().joint_angle(0) - q_goal));
    }
    if (J > 0.0) {
      EXPECT_LT(late_error, 0.005) << "settles within 5 mrad after 0.3 s";
    } else {
      EXPECT_GT(late_error, 0.05) << "without the rotor the explicit law does not settle";
    }
  }
}

TEST(ServoModel, TorqueSaturationReachesThePhysics) {
  // A horizontal arm whose gravity torque is twice the stall torque, commanded far upwards: the
  // servo gives exactly its stall torque and the arm accelerates down with (m g l - tau_stall)/I.
  const double m = 2.0 * 8.4 / (9.81 * 0.3), l = 0.3, rg = 0.03;
  const double I = m * (rg * rg + l * l);
  for (const Actuation a : {Actuation::explicit_torque, Actuation::implicit_motor}) {
    Simulation sim(testing::pendulum_rig(m, l, rg), rig_config(a, 9.81));
    const double q[1] = {std::numbers::pi / 2};
    sim.world().place(q, Eigen::Isometry3d::Identity());
    sim.set_command(goal(q[0] + 1.0));
    sim.step();
    // Rotating about +y by +pi/2 puts the CoM at -x: gravity turns the arm back towards 0.
    const double alpha = sim.world().joint_rate(0) / sim.step_s();
    EXPECT_NEAR(alpha, -(m * 9.81 * l - 8.4) / I, 0.02 * (m * 9.81 * l - 8.4) / I) << to_string(a);
    double max_tau = 0.0, max_current = 0.0;
    for (int k = 0; k < 200; ++k) {
      sim.step();
      max_tau = std::max(max_tau, std::abs(sim.servo_state(0).torque_nm));
      max_current = std::max(max_current, std::abs(sim.servo_state(0).current_a));
    }
    EXPECT_LE(max_tau, 8.4 + 1e-9);
    EXPECT_GT(max_tau, 8.0);
    EXPECT_LE(max_current, 5.2 + 1e-9);
  }
}

TEST(ServoModel, SpeedStaysBelowNoLoadSpeedAndVelocityLimit) {
  for (const double limit_rpm : {0.0, 20.0}) {
    SimConfig c = rig_config(Actuation::explicit_torque, 0.0);
    c.servo.velocity_limit_rad_s = limit_rpm * 2.0 * std::numbers::pi / 60.0;
    Simulation sim(testing::pendulum_rig(0.5, 0.06, 0.02), c);
    sim.set_command(goal(2.0));  // far: PWM saturates, the servo slews
    double max_rate = 0.0;
    for (int k = 0; k < 300; ++k) {
      sim.step();
      max_rate = std::max(max_rate, sim.world().joint_rate(0));
    }
    const double v_max = limit_rpm > 0.0 ? limit_rpm * 2.0 * std::numbers::pi / 60.0 : 4.71;
    EXPECT_LE(max_rate, v_max * 1.001) << limit_rpm;
    EXPECT_GT(max_rate, v_max * 0.95) << limit_rpm;
  }
}

TEST(ServoModel, TemperatureFollowsTheFirstOrderThermalModel) {
  const ServoParams p = make_servo_params(ServoSpec{}, ServoConfig{}, PidGainsTicks{});
  ServoState s = initial_servo_state(p);
  const double tau = 2.0, dt = 0.01;
  const double i = tau / (8.4 / 5.2);
  const double rise_inf = i * i * (12.0 / 5.2) * 4.0;                     // I^2 R R_th
  for (int k = 0; k < 30000; ++k) servo_after_step(p, s, tau, 12.0, dt);  // one time constant
  EXPECT_NEAR(s.current_a, i, 1e-12);
  EXPECT_NEAR(s.temperature_c - 25.0, rise_inf * (1.0 - std::exp(-1.0)), 0.01 * rise_inf);
  const double hot = s.temperature_c - 25.0;
  for (int k = 0; k < 30000; ++k) servo_after_step(p, s, 0.0, 12.0, dt);
  EXPECT_NEAR(s.temperature_c - 25.0, hot * std::exp(-1.0), 0.01 * hot);
  EXPECT_EQ(s.error_bits, 0);
}

// Two servos in parallel carrying a torque between them each heat like one servo carrying half
// of it: the joint's temperature is each servo's, not that of one servo carrying both currents.
TEST(ServoModel, ParallelServosEachHeatByTheirShare) {
  ServoSpec pair;
  pair.parallel_count = 2;
  pair.stall_torque_nm = 2 * 8.4;
  pair.stall_current_a = 2 * 5.2;
  const ServoParams two = make_servo_params(pair, ServoConfig{}, PidGainsTicks{});
  const ServoParams one = make_servo_params(ServoSpec{}, ServoConfig{}, PidGainsTicks{});
  ServoState s2 = initial_servo_state(two), s1 = initial_servo_state(one);
  for (int k = 0; k < 30000; ++k) {
    servo_after_step(two, s2, 4.0, 12.0, 0.01);  // the pair carries 4 N m,
    servo_after_step(one, s1, 2.0, 12.0, 0.01);  // each of its servos 2 N m
  }
  EXPECT_NEAR(s2.current_a, 2.0 * s1.current_a, 1e-12);
  EXPECT_NEAR(s2.temperature_c, s1.temperature_c, 1e-9);
  EXPECT_GT(s1.temperature_c, 30.0);
}

TEST(ServoModel, OverheatingShutsTheServoDown) {
  const ServoParams p = make_servo_params(ServoSpec{}, ServoConfig{}, PidGainsTicks{});
  ServoState s = initial_servo_state(p);
  for (int k = 0; k < 100000 && !s.torque_off; ++k) servo_after_step(p, s, 6.0, 12.0, 0.01);
  EXPECT_TRUE(s.torque_off);
  EXPECT_EQ(s.error_bits & kErrorOverheating, kErrorOverheating);
  const ServoDrive d = servo_drive(p, s, 1.0, 0.0, 1.0, true, 12.0, 0.001, false);
  EXPECT_EQ(d.torque_max_nm, 0.0);
}

TEST(ServoModel, EncoderTicksAndGainUnits) {
  EXPECT_EQ(angle_to_ticks(0.0), 2048);
  EXPECT_EQ(angle_to_ticks(std::numbers::pi), 4096);
  EXPECT_EQ(angle_to_ticks(0.49 * kRadPerTick), 2048);
  EXPECT_EQ(angle_to_ticks(0.51 * kRadPerTick), 2049);
  EXPECT_DOUBLE_EQ(ticks_to_angle(2048 + 1024), std::numbers::pi / 2);
  const ServoParams p =
      make_servo_params(ServoSpec{}, ServoConfig{}, PidGainsTicks{1280, 6553, 160});
  EXPECT_DOUBLE_EQ(p.kp_pwm_per_tick, 10.0);
  EXPECT_NEAR(p.ki_pwm_per_tick_ms, 0.1, 1e-4);
  EXPECT_DOUBLE_EQ(p.kd_pwm_per_tick, 10.0);
  // 10 ticks of error for 1 ms at KpP = 10, KpI = 6553/65536 -> 100 + 1 PWM units (D: first
  // sample has no derivative); a goal inside the play gives nothing.
  ServoState s = initial_servo_state(p);
  servo_drive(p, s, 10 * kRadPerTick, 0.0, 1.0, true, 12.0, 0.001, false);
  EXPECT_NEAR(s.pwm, 100.0 + (6553.0 / 65536.0) * 10 * 1.0, 1e-9);
  ServoConfig play;
  play.backlash_rad = 30 * kRadPerTick;
  const ServoParams pb = make_servo_params(ServoSpec{}, play, PidGainsTicks{});
  ServoState sb = initial_servo_state(pb);
  servo_drive(pb, sb, 10 * kRadPerTick, 0.0, 1.0, true, 12.0, 0.001, false);
  EXPECT_EQ(sb.pwm, 0.0);
}

TEST(ServoModel, OneCycleDelayAppliesEachCommandOnePeriodLater) {
  SimConfig c = rig_config(Actuation::explicit_torque, 0.0);
  c.servo.command_delay_cycles = 1;
  Simulation sim(testing::pendulum_rig(0.2, 0.05, 0.02), c);
  sim.set_command(goal(0.0));
  sim.step();
  sim.set_command(goal(0.5));  // latched, not yet active
  sim.step();
  EXPECT_NEAR(sim.world().joint_angle(0), 0.0, 1e-9);
  sim.set_command(goal(0.5));  // now the 0.5 command is active
  sim.step();
  EXPECT_GT(sim.world().joint_angle(0), 1e-4);
}

}  // namespace
}  // namespace capstep::sim
