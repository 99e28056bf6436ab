#include "control/gait/stepping_gait.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "tests/control/balance/allocation_probe.hpp"

namespace capstep::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SteppingGaitParams params() { return SteppingGaitParams{}; }

// Lateral sole position in the trunk frame (hip frames at +-w/2).
double y_in_trunk(const SteppingGait& g, GaitLeg leg) {
  const double half = 0.5 * g.params().hip_width;
  return g.foot(leg).p_hip_sole[1] + (leg == GaitLeg::left ? half : -half);
}
GaitLeg swing_leg(const SteppingGait& g) {
  return g.support_leg() == GaitLeg::left ? GaitLeg::right : GaitLeg::left;
}

static_assert(noexcept(std::declval<SteppingGait&>().update(0.0, GaitCommand{}, 0.0)));

TEST(SteppingGait, StartsStandingUnderTheHips) {
  SteppingGait g(params());
  EXPECT_EQ(g.support_sign(), 1);
  for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
    EXPECT_NEAR(g.foot(leg).p_hip_sole[1], 0.0, 1e-15);
    EXPECT_NEAR(g.foot(leg).p_hip_sole[2], -g.params().leg_height, 1e-15);
  }
}

TEST(SteppingGait, RejectsBadParameters) {
  SteppingGaitParams p = params();
  p.min_step_time = 0.0;
  EXPECT_THROW(SteppingGait{p}, std::invalid_argument);
}

// The open-loop controller commands T = T_step - t: the exchange lands on T_step.
TEST(SteppingGait, ExchangeLandsWhenTheCommandedTimeRunsOut) {
  SteppingGait g(params());
  const double dt = 0.001, t_step = 0.35;
  double t = 0.0;
  int exchanges = 0;
  for (int i = 0; i < 1100; ++i) {
    const double remaining = t_step - g.time_in_step();
    if (g.update(dt, {remaining, 0.11 * g.support_sign()}, kNaN)) {
      ++exchanges;
      EXPECT_NEAR(t + dt, exchanges * t_step, 1.5 * dt);
    }
    t += dt;
  }
  EXPECT_EQ(exchanges, 3);
}

// Sagittal placement: the swing foot lands sagittal_step ahead of the support foot (clamped to
// sagittal_max_step), the support foot returns under its hip over the next step, and neither foot
// jumps at the exchange.
TEST(SteppingGait, SwingFootLandsTheSagittalStepAheadOfTheSupportFoot) {
  SteppingGaitParams p = params();
  p.sagittal_gain = 0.5;
  p.sagittal_max_step = 0.05;
  SteppingGait g(p);
  const double dt = 0.001;
  const double x_cmd[3] = {0.03, -0.08, 0.0};  // the second is clamped to -0.05
  const double x_want[3] = {0.03, -0.05, 0.0};
  double x_prev[2] = {0.0, 0.0};
  int step = 0;
  for (int i = 0; i < 2000 && step < 3; ++i) {
    const GaitLeg swing = swing_leg(g);
    const GaitLeg support = g.support_leg();
    const double x_swing_before = g.foot(swing).p_hip_sole[0];
    const double x_support_before = g.foot(support).p_hip_sole[0];
    const bool exchanged =
        g.update(dt, {0.3 - g.time_in_step(), 0.12 * g.support_sign(), x_cmd[step]}, kNaN);
    for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
      const double x = g.foot(leg).p_hip_sole[0];
      EXPECT_LT(std::abs(x - x_prev[static_cast<std::size_t>(leg)]), 0.002) << "foot jumped";
      x_prev[static_cast<std::size_t>(leg)] = x;
    }
    if (exchanged) {
      // At touchdown (the cycle before the exchange), swing minus support = the step.
      EXPECT_NEAR(x_swing_before - x_support_before, x_want[step], 2e-4) << "step " << step;
      ++step;
    }
  }
  EXPECT_EQ(step, 3);
  // After a step with sagittal_step 0 the new support foot is back under its hip.
  for (int i = 0; i < 300 && !g.update(dt, {0.3 - g.time_in_step(), 0.12 * g.support_sign(), 0.0}, kNaN); ++i) {
  }
  EXPECT_NEAR(g.foot(GaitLeg::left).p_hip_sole[0], 0.0, 1e-3);
  EXPECT_NEAR(g.foot(GaitLeg::right).p_hip_sole[0], 0.0, 1e-3);
}

// Walking: each touchdown lands the stride (plus the sagittal step) ahead, the support foot
// passes under the hip at a constant rate, and the leg odometry adds up the commanded strides.
TEST(SteppingGait, WalkingStridesLandAheadAndTheOdometryAddsThemUp) {
  SteppingGait g(params());
  const double dt = 0.001, stride = 0.04;
  int steps = 0;
  double x_support_prev = 0.0;
  for (int i = 0; i < 5000 && steps < 8; ++i) {
    GaitCommand c{0.3 - g.time_in_step(), 0.12 * g.support_sign(), 0.0};
    c.stride = stride;
    const GaitLeg support = g.support_leg();
    const double xs = g.foot(support).p_hip_sole[0];
    const double xw = g.foot(swing_leg(g)).p_hip_sole[0];
    const bool exchanged = g.update(dt, c, kNaN);
    if (exchanged) {
      if (steps >= 1) {
        EXPECT_NEAR(xw - xs, stride, 2e-3) << "step " << steps;
      }
      ++steps;
    } else if (steps >= 2 && g.phase() > 0.1 && g.phase() < 0.9) {
      // The trunk moves over the support foot at stride / step time, no stop within the step.
      const double rate = (g.foot(support).p_hip_sole[0] - x_support_prev) / dt;
      EXPECT_LT(rate, 0.0) << "the support foot moves backward under the trunk";
    }
    x_support_prev = g.foot(g.support_leg()).p_hip_sole[0];
  }
  ASSERT_EQ(steps, 8);
  // The first step starts under the hips: 7 strides landed after it, but the first only half
  // counts for the midpoint; the odometry is the midpoint of the soles.
  EXPECT_NEAR(g.odometry().x, 7.5 * stride, 0.5 * stride);
  // Laterally the midpoint sits (step size - hip width) / 2 off where the robot stood: the feet
  // step 0.12 m apart from hips 0.11 m apart.
  EXPECT_NEAR(g.odometry().y, 0.5 * (0.12 - g.params().hip_width), 1e-9);
  EXPECT_NEAR(g.odometry().yaw, 0.0, 1e-12);
  EXPECT_NEAR(g.planned_stride_sum(), 8 * stride, 1e-9);
}

TEST(SteppingGait, TurningYawsTheFeetAgainstTheTrunkAndTheOdometryTurns) {
  SteppingGait g(params());
  const double dt = 0.001, turn = 0.1;
  int steps = 0;
  for (int i = 0; i < 5000 && steps < 6; ++i) {
    GaitCommand c{0.3 - g.time_in_step(), 0.12 * g.support_sign(), 0.0};
    c.turn = turn;
    const double yaw_swing = g.foot(swing_leg(g)).yaw, yaw_support = g.foot(g.support_leg()).yaw;
    if (g.update(dt, c, kNaN)) {
      if (steps >= 1) {
        // At touchdown the feet are a turn apart: the swing at +turn/2, the support at -turn/2.
        EXPECT_NEAR(yaw_swing, 0.5 * turn, 2e-3);
        EXPECT_NEAR(yaw_support, -0.5 * turn, 2e-3);
      }
      ++steps;
    }
  }
  ASSERT_EQ(steps, 6);
  // The first step turns the swing foot by turn / 2 from straight; each later one by turn.
  EXPECT_NEAR(g.odometry().yaw, 5.5 * turn - 0.5 * 0.5 * turn, 0.5 * turn);
}

TEST(SteppingGait, RejectsBadSagittalParameters) {
  SteppingGaitParams p = params();
  p.sagittal_gain = -0.1;
  EXPECT_THROW(SteppingGait{p}, std::invalid_argument);
  p = params();
  p.sagittal_max_step = -0.01;
  EXPECT_THROW(SteppingGait{p}, std::invalid_argument);
}

TEST(SteppingGait, PhaseRateIsLimitedByTheFastestStep) {
  SteppingGait g(params());
  const double dt = 0.001;
  int cycles = 1;
  while (!g.update(dt, {0.0, 0.11}, kNaN)) ++cycles;  // "step now" from the start of the step
  EXPECT_NEAR(cycles * dt, g.params().min_step_time, 1.5 * dt);
  // Late in a step (within one cycle at the fastest rate), a T shorter than a cycle finishes it.
  while (g.phase() < 0.995) ASSERT_FALSE(g.update(dt, {0.3, -0.11}, kNaN));
  EXPECT_TRUE(g.update(dt, {0.0005, -0.11}, kNaN));
}

// A T that never shrinks (the CoM in double support does not reach delta) cannot freeze the gait.
TEST(SteppingGait, EveryStepEndsWithinTheSlowestStepTime) {
  SteppingGait g(params());
  const double dt = 0.001;
  int cycles = 1;
  while (!g.update(dt, {0.3, 0.11}, kNaN)) ++cycles;
  EXPECT_LE(cycles * dt, g.params().max_step_time + dt);
  EXPECT_GT(cycles * dt, 0.5 * g.params().max_step_time);
  cycles = 1;
  while (!g.update(dt, {5.0, -0.11}, kNaN)) ++cycles;  // "wait": as slow as allowed
  EXPECT_NEAR(cycles * dt, g.params().max_step_time, 1.5 * dt);
}

TEST(SteppingGait, TouchdownPutsTheFootAtTheCommandedStepAndFeetStayContinuous) {
  SteppingGait g(params());
  const double dt = 0.001;
  const double sizes[] = {0.11, 0.16, 0.09, 0.2};
  double prev_l = y_in_trunk(g, GaitLeg::left), prev_r = y_in_trunk(g, GaitLeg::right);
  double prev_zl = g.foot(GaitLeg::left).p_hip_sole[2];
  int k = 0;
  while (k < 4) {
    const double s = g.support_sign() * sizes[k];
    const double support_before = y_in_trunk(g, g.support_leg());
    const GaitLeg swing_before = swing_leg(g);
    const bool ex = g.update(dt, {0.3 - g.time_in_step(), s}, kNaN);
    if (ex) {
      // The old swing foot is now the support foot, at the commanded offset from the old one.
      EXPECT_EQ(g.support_leg(), swing_before);
      const double old_support_now = y_in_trunk(g, swing_leg(g));
      EXPECT_NEAR(y_in_trunk(g, g.support_leg()) - old_support_now, s, 1e-12);
      (void)support_before;
      ++k;
    }
    const double l = y_in_trunk(g, GaitLeg::left), r = y_in_trunk(g, GaitLeg::right);
    EXPECT_LT(std::abs(l - prev_l), 0.003) << "left foot jumps";
    EXPECT_LT(std::abs(r - prev_r), 0.003) << "right foot jumps";
    EXPECT_LT(std::abs(g.foot(GaitLeg::left).p_hip_sole[2] - prev_zl), 0.002);
    prev_l = l;
    prev_r = r;
    prev_zl = g.foot(GaitLeg::left).p_hip_sole[2];
  }
}

TEST(SteppingGait, SupportLegStaysExtendedSwingLiftsAndTrunkSwaysOverTheStanceFoot) {
  SteppingGait g(params());
  const SteppingGaitParams& p = g.params();
  const double dt = 0.001;
  double max_lift = 0.0, max_sway = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const int l = g.support_sign();
    const double phase = g.phase();
    EXPECT_DOUBLE_EQ(g.foot(g.support_leg()).p_hip_sole[2], -p.leg_height);
    max_lift = std::max(max_lift, g.foot(swing_leg(g)).p_hip_sole[2] + p.leg_height);
    // Support foot under the trunk's side -l w/2 at rest; the sway moves it toward the midline
    // (the trunk, and the CoM, over the stance foot), most at mid-step.
    const double shift = l * (y_in_trunk(g, g.support_leg()) + l * 0.5 * p.hip_width);
    if (std::abs(phase - 0.5) < 0.01) max_sway = std::max(max_sway, shift);
    g.update(dt, {0.3 - g.time_in_step(), l * 0.11}, kNaN);
  }
  EXPECT_NEAR(max_lift, p.step_height, 1e-4);
  EXPECT_NEAR(max_sway, p.sway_amplitude, 1e-4);
}

TEST(SteppingGait, EarlyTouchdownEndsTheStepWithoutLateralJump) {
  SteppingGait g(params());
  const double dt = 0.001;
  for (int i = 0; i < 100; ++i) g.update(dt, {0.3 - g.time_in_step(), 0.11}, -0.02);
  EXPECT_EQ(g.support_sign(), 1) << "touchdown before early_touchdown_phase is ignored";
  bool ex = false;
  double y_swing = 0.0;
  while (!ex) {
    y_swing = y_in_trunk(g, GaitLeg::left);
    ex = g.update(dt, {0.3 - g.time_in_step(), 0.11}, g.phase() > 0.7 ? -0.01 : kNaN);
  }
  EXPECT_EQ(g.support_sign(), -1);
  EXPECT_LT(g.time_in_step(), 1e-12);
  EXPECT_NEAR(y_in_trunk(g, GaitLeg::left), y_swing, 0.002);
}

TEST(SteppingGait, MirrorSymmetric) {
  SteppingGait a(params()), b(params());
  a.reset(1);
  b.reset(-1);
  for (int i = 0; i < 900; ++i) {
    const double ta = 0.31 - a.time_in_step();
    const double tb = 0.31 - b.time_in_step();
    a.update(0.001, {ta, a.support_sign() * 0.13}, kNaN);
    b.update(0.001, {tb, b.support_sign() * 0.13}, kNaN);
    ASSERT_EQ(a.support_sign(), -b.support_sign());
    EXPECT_DOUBLE_EQ(a.foot(GaitLeg::left).p_hip_sole[1], -b.foot(GaitLeg::right).p_hip_sole[1]);
    EXPECT_DOUBLE_EQ(a.foot(GaitLeg::left).p_hip_sole[2], b.foot(GaitLeg::right).p_hip_sole[2]);
  }
}

// The trunk lean turns the trunk, not the feet: seen from a level frame at the hip centre
// (R_x(phi) applied to the trunk-frame targets), both soles stay level and exactly where the gait
// without lean puts them; the lean is toward the stance leg and vanishes at the exchanges.
TEST(SteppingGait, TrunkLeanTurnsTheTrunkTowardTheStanceLegAndLeavesTheFeetLevel) {
  SteppingGaitParams p = params();
  SteppingGait flat(p);
  p.trunk_lean = 0.1;
  SteppingGait leaned(p);
  const double dt = 0.001, half = 0.5 * p.hip_width;
  double max_phi = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const GaitCommand cmd{0.3 - flat.time_in_step(), 0.12 * flat.support_sign()};
    const bool ex_flat = flat.update(dt, cmd, kNaN);
    const bool ex_leaned = leaned.update(dt, cmd, kNaN);
    ASSERT_EQ(ex_flat, ex_leaned);
    ASSERT_EQ(flat.support_sign(), leaned.support_sign());
    const double phi = -leaned.foot(GaitLeg::left).roll;
    EXPECT_DOUBLE_EQ(leaned.foot(GaitLeg::right).roll, -phi);
    // Toward the stance leg: +x roll leans toward -y, the right leg (support_sign +1).
    if (std::abs(phi) > 1e-6) {
      EXPECT_GT(phi * leaned.support_sign(), 0.0);
    }
    max_phi = std::max(max_phi, std::abs(phi));
    if (ex_leaned) {
      EXPECT_NEAR(phi, 0.0, 1e-12) << "the lean starts from upright each step";
    }
    for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
      const double hip_y = leg == GaitLeg::left ? half : -half;
      const auto& t = leaned.foot(leg).p_hip_sole;
      const double y = t[1] + hip_y, z = t[2];
      const double y_level = std::cos(phi) * y - std::sin(phi) * z;
      const double z_level = std::sin(phi) * y + std::cos(phi) * z;
      EXPECT_NEAR(t[0], flat.foot(leg).p_hip_sole[0], 1e-12);
      EXPECT_NEAR(y_level - hip_y, flat.foot(leg).p_hip_sole[1], 1e-12);
      EXPECT_NEAR(z_level, flat.foot(leg).p_hip_sole[2], 1e-12);
      EXPECT_EQ(flat.foot(leg).roll, 0.0);
    }
  }
  EXPECT_NEAR(max_phi, 0.1, 1e-4) << "the full lean at mid-step";
}

// An early touchdown ends the step with lean left over: it blends out over the new step, with no
// jump of the trunk (the sole roll) or of the feet seen from the level frame. (The touching-down
// foot's height does jump to the ground, as without lean; turned by the lean, that jump would show
// in the trunk frame's y.)
TEST(SteppingGait, TrunkLeanHasNoJumpAtAnEarlyTouchdown) {
  SteppingGaitParams p = params();
  p.trunk_lean = 0.1;
  SteppingGait g(p);
  const double dt = 0.001, half = 0.5 * p.hip_width;
  auto level_y = [&](GaitLeg leg) {
    const double phi = -g.foot(leg).roll;
    const auto& t = g.foot(leg).p_hip_sole;
    const double y = t[1] + (leg == GaitLeg::left ? half : -half);
    return std::cos(phi) * y - std::sin(phi) * t[2];
  };
  double roll = g.foot(GaitLeg::left).roll, max_droll = 0.0, max_dfoot = 0.0;
  std::array<double, 2> y{level_y(GaitLeg::left), level_y(GaitLeg::right)};
  int exchanges = 0;
  double roll_at_touchdown = 0.0;
  for (int i = 0; i < 1500; ++i) {
    const bool ex = g.update(dt, {0.3 - g.time_in_step(), 0.11 * g.support_sign()},
                             g.phase() > 0.7 ? -0.01 : kNaN);
    if (ex && ++exchanges == 1) roll_at_touchdown = roll;
    max_droll = std::max(max_droll, std::abs(g.foot(GaitLeg::left).roll - roll));
    roll = g.foot(GaitLeg::left).roll;
    const std::array<double, 2> now{level_y(GaitLeg::left), level_y(GaitLeg::right)};
    for (int k = 0; k < 2; ++k) max_dfoot = std::max(max_dfoot, std::abs(now[k] - y[k]));
    y = now;
  }
  ASSERT_GE(exchanges, 3);
  EXPECT_GT(std::abs(roll_at_touchdown), 0.05) << "the touchdown came with the lean still on";
  EXPECT_LT(max_droll, 0.002) << "rad per 1 ms cycle";
  EXPECT_LT(max_dfoot, 0.0005) << "m per 1 ms cycle";
}

TEST(SteppingGait, RejectsAnImplausibleTrunkLean) {
  SteppingGaitParams p = params();
  p.trunk_lean = 0.5;
  EXPECT_THROW(SteppingGait{p}, std::invalid_argument);
}

// The lip profile: over a step of the nominal time the trunk's distance from the support foot is
// the pendulum's own orbit, d'' = omega^2 d (the pivot under the stance foot), from where the
// step began to midway to the commanded touchdown; apex (d0 + d1) / (2 cosh(omega T / 2)).
TEST(SteppingGait, LipSwayMovesTheTrunkOnThePendulumsOrbit) {
  SteppingGaitParams p = params();
  p.sway_profile = SwayProfile::lip;
  p.hip_width = 0.16;
  p.lip_omega = 3.96;
  p.lip_step_time = 0.43;
  SteppingGait g(p);
  const double dt = 0.0005, S = 0.17;
  // Distance of the trunk (y = 0) from the support sole, on the swing side.
  auto d = [&] { return -g.support_sign() * y_in_trunk(g, g.support_leg()); };
  // Settle one step onto the commanded step size, then check the next one.
  int exchanges = 0;
  while (exchanges < 1) {
    if (g.update(dt, {p.lip_step_time - g.time_in_step(), S * g.support_sign()}, kNaN)) ++exchanges;
  }
  const double d0 = d();
  EXPECT_NEAR(d0, 0.5 * S, 1e-9);  // the trunk stands midway at the exchange
  const double w2 = p.lip_omega * p.lip_omega;
  double prev2 = d0, prev1 = d0, apex = d0;
  int samples = 0;
  while (!g.update(dt, {p.lip_step_time - g.time_in_step(), S * g.support_sign()}, kNaN)) {
    const double now = d();
    apex = std::min(apex, now);
    if (samples++ >= 2) {  // second difference against the pendulum's acceleration
      EXPECT_NEAR((now - 2.0 * prev1 + prev2) / (dt * dt), w2 * prev1, 2e-3 * w2 * prev1);
    }
    prev2 = prev1;
    prev1 = now;
  }
  EXPECT_NEAR(apex, S / (2.0 * std::cosh(0.5 * p.lip_omega * p.lip_step_time)), 1e-5);
  EXPECT_NEAR(d(), 0.5 * S, 1e-9);  // and midway again at the next exchange
}

TEST(SteppingGait, LipSwayNeedsThePendulum) {
  SteppingGaitParams p = params();
  p.sway_profile = SwayProfile::lip;
  p.lip_omega = 0.0;
  EXPECT_THROW(SteppingGait{p}, std::invalid_argument);
}

// With step_rate_filter_s the phase rate follows (1 - s) / T through a first-order lag: a T that
// drops from the nominal to a tenth of it raises the rate by 1 - e^-1 of the jump after tau.
// single_support: hold freezes the support sole in the trunk frame from the lift to the touchdown
// (the body above the stance ankle is one rigid pendulum): it sways only in double support, the
// swing foot still lands at the commanded step, and a step with hold_single_support = false (the
// start-up steps) sways all step long.
TEST(SteppingGait, HoldKeepsTheSupportPostureFromTheLiftToTheTouchdown) {
  SteppingGaitParams p = params();
  p.lift_start_phase = 0.3;
  p.sway_amplitude = 0.01;
  p.single_support = SingleSupport::hold;
  const double dt = 0.001, T = 0.4, S = 0.13;
  for (const bool hold : {true, false}) {
    SteppingGait g(p);
    // Finish the first step (from standing), then watch a whole one.
    while (!g.update(dt, {T - g.time_in_step(), S * g.support_sign(), 0.0, hold}, kNaN)) {
    }
    const GaitLeg support = g.support_leg();
    double y_lift = kNaN, max_dev_single = 0.0, ds_travel = 0.0, y_prev = y_in_trunk(g, support);
    double swing_at_end = kNaN;
    bool exchanged = false;
    while (!exchanged) {
      const double y_sw_before = y_in_trunk(g, swing_leg(g)) - y_in_trunk(g, support);
      exchanged = g.update(dt, {T - g.time_in_step(), S * g.support_sign(), 0.0, hold}, kNaN);
      if (exchanged) {
        swing_at_end = y_sw_before;
        break;
      }
      const double y = y_in_trunk(g, support);
      if (g.phase() < p.lift_start_phase) {
        ds_travel += std::abs(y - y_prev);
      } else {
        if (std::isnan(y_lift)) y_lift = y;
        max_dev_single = std::max(max_dev_single, std::abs(y - y_lift));
      }
      y_prev = y;
    }
    EXPECT_GT(ds_travel, 1e-3) << "the sway moves the trunk in double support (hold " << hold << ")";
    if (hold) {
      EXPECT_LT(max_dev_single, 1e-12);
    } else {
      EXPECT_GT(max_dev_single, 5e-3);
    }
    // The swing foot approaches the commanded step relative to the support foot either way.
    EXPECT_NEAR(std::abs(swing_at_end), S, 2e-3) << "hold " << hold;
  }
}

TEST(SteppingGait, StepRateFilterLagsThePhaseRateBehindTheTiming) {
  SteppingGaitParams p = params();
  p.min_step_time = 0.01;
  p.max_step_time = 2.0;
  p.step_rate_filter_s = 0.05;
  SteppingGait lagged(p);
  p.step_rate_filter_s = 0.0;
  SteppingGait direct(p);
  const double dt = 0.001;
  for (int i = 0; i < 100; ++i) {  // 0.1 s at the nominal rate 1 / 0.5 s
    lagged.update(dt, {0.5 - lagged.time_in_step(), 0.11}, kNaN);
    direct.update(dt, {0.5 - direct.time_in_step(), 0.11}, kNaN);
  }
  EXPECT_NEAR(lagged.phase(), direct.phase(), 1e-9);  // a steady rate passes unchanged
  // T drops to 0.04 s: the direct rate jumps to (1 - s) / 0.04, the lagged one approaches it.
  const double s0 = lagged.phase();
  const double r_nominal = 1.0 / 0.5, r_target = (1.0 - s0) / 0.04;
  double s_prev = s0;
  for (int i = 0; i < 50; ++i) {
    s_prev = lagged.phase();
    lagged.update(dt, {(1.0 - lagged.phase()) / ((1.0 - s0) / 0.04)}, kNaN);
  }
  const double rate = (lagged.phase() - s_prev) / dt;
  EXPECT_NEAR((rate - r_nominal) / (r_target - r_nominal), 1.0 - std::exp(-1.0), 0.03);
  direct.update(dt, {0.04, 0.11}, kNaN);
  EXPECT_NEAR((direct.phase() - s0) / dt, r_target, 1e-6);
}

TEST(SteppingGait, UpdateDoesNotAllocate) {
  SteppingGait g(params());
  capstep::test::AllocationScope scope;
  for (int i = 0; i < 5000; ++i)
    g.update(0.001, {0.3 - g.time_in_step(), 0.12 * g.support_sign()}, kNaN);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace capstep::control
