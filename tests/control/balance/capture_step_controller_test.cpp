#include "control/balance/capture_step_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/balance/lip_plant.hpp"

namespace capstep::control {
namespace {

CaptureStepParams params() {
  CaptureStepParams p;
  p.omega = 4.0;
  p.alpha = 0.04;
  p.delta = 0.055;
  p.nominal_step_size = 0.11;
  p.min_step_size = 0.06;
  p.max_step_size = 0.40;
  p.max_step_time = 2.0;
  p.crossing_wait_time = 0.4;
  return p;
}

double exchange_speed(const CaptureStepParams& p) {
  return p.omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha);
}

StepCommand eval(const CaptureStepParams& p, BalanceMode mode, double y, double yd, int l,
                 double f = 0.0, double t_in_step = 0.0) {
  return compute_capture_step(p, mode, CaptureStepInput{y, yd, l, t_in_step, f});
}

TEST(CaptureStepController, ValidateNamesTheBadField) {
  EXPECT_EQ(validate(params()), "");
  CaptureStepParams p = params();
  p.delta = 0.03;
  EXPECT_NE(validate(p).find("delta"), std::string::npos);
  p = params();
  p.omega = std::nan("");
  EXPECT_NE(validate(p).find("omega"), std::string::npos);
}

TEST(CaptureStepController, NominalOrbitIsAFixedPoint) {
  const CaptureStepParams p = params();
  const double tau = nominal_half_step_time(p);
  for (const int l : {1, -1}) {
    const StepCommand c = eval(p, BalanceMode::timing_step, l * p.delta, -l * exchange_speed(p), l);
    EXPECT_EQ(c.status, CaptureStepCase::nominal);
    EXPECT_NEAR(c.T, 2 * tau, 1e-12);
    EXPECT_NEAR(c.F, l * p.delta, 1e-12);
    EXPECT_NEAR(c.step_size, l * 2 * p.delta, 1e-12);
    EXPECT_FALSE(c.clamped);
  }
}

// On the ideal LIP, T brings the CoM to delta and F puts the following apex at alpha.
TEST(CaptureStepController, TimingReachesDeltaAndStepReachesAlpha) {
  const CaptureStepParams p = params();
  int checked = 0;
  for (double y = 0.01; y < p.delta; y += 0.005) {
    for (double yd = -0.6; yd <= 0.6; yd += 0.05) {
      for (const int l : {1, -1}) {
        const StepCommand c = eval(p, BalanceMode::timing_step, l * y, l * yd, l);
        if (c.status != CaptureStepCase::nominal || c.clamped) continue;
        test::LipPlant plant{p.omega, 0.0, {l * y, l * yd}, l};
        plant.propagate(c.T);
        EXPECT_NEAR(plant.s.y, l * p.delta, 1e-9) << y << " " << yd;
        plant.exchange(c.step_size);
        const double t_apex = lip_time_to_apex(plant.s, p.omega);
        ASSERT_GT(t_apex, 0.0);
        plant.propagate(t_apex);
        // New support sign -l: the CoM sits at -l * alpha... mirrored: |apex| = alpha.
        EXPECT_NEAR(plant.s.y, plant.support_sign * p.alpha, 1e-9);
        EXPECT_NEAR(plant.s.ydot, 0.0, 1e-9);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

// A pendulum that pivots outside the sole (a compliant ankle, fitted by `capstep identify`):
// ydd = C (y - p), p mirrored. The controller's T brings the CoM to delta and its step puts the
// next apex at alpha, both measured from the soles; the nominal orbit stays a fixed point.
TEST(CaptureStepController, AboutAnIdentifiedPivotReachesDeltaAndAlphaFromTheSoles) {
  CaptureStepParams p = params();
  p.identified_pivot = -0.03;
  p.omega = 2.5;
  ASSERT_EQ(validate(p), "");
  const double c = p.identified_pivot;
  const double w_ex = p.omega * std::sqrt(std::pow(p.delta - c, 2) - std::pow(p.alpha - c, 2));
  EXPECT_NEAR(nominal_half_step_time(p), std::acosh((p.delta - c) / (p.alpha - c)) / p.omega,
              1e-12);
  for (const int l : {1, -1}) {
    const StepCommand n = eval(p, BalanceMode::timing_step, l * p.delta, -l * w_ex, l);
    EXPECT_EQ(n.status, CaptureStepCase::nominal);
    EXPECT_NEAR(n.T, 2 * nominal_half_step_time(p), 1e-12);
    EXPECT_NEAR(n.step_size, l * 2 * p.delta, 1e-12);
  }
  int checked = 0;
  for (double y = 0.01; y < p.delta; y += 0.005) {
    for (double yd = -0.4; yd <= 0.4; yd += 0.05) {
      for (const int l : {1, -1}) {
        const StepCommand cmd = eval(p, BalanceMode::timing_step, l * y, l * yd, l);
        if (cmd.status != CaptureStepCase::nominal || cmd.clamped) continue;
        // The plant about its pivot: y measured from the pivot at l c of the support frame.
        test::LipPlant plant{p.omega, 0.0, {l * (y - c), l * yd}, l};
        plant.propagate(cmd.T);
        EXPECT_NEAR(plant.s.y + l * c, l * p.delta, 1e-9) << y << " " << yd;
        // New foot at S; the CoM from the new pivot: y - S - (new sign) c.
        plant.s.y += l * c - cmd.step_size + l * c;
        plant.support_sign = -l;
        const double t_apex = lip_time_to_apex(plant.s, p.omega);
        ASSERT_GT(t_apex, -1e-9);  // 0 where the CoM reaches delta at rest
        plant.propagate(t_apex);
        EXPECT_NEAR(plant.s.y + plant.support_sign * c, plant.support_sign * p.alpha, 1e-9);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(CaptureStepController, MirrorSymmetry) {
  const CaptureStepParams p = params();
  for (const BalanceMode mode : {BalanceMode::open_loop, BalanceMode::timing,
                                 BalanceMode::timing_step, BalanceMode::timing_step_learning}) {
    for (double y = -0.05; y < 0.2; y += 0.013) {
      for (double yd = -0.7; yd <= 0.7; yd += 0.07) {
        const StepCommand a = eval(p, mode, y, yd, 1, 0.01, 0.1);
        const StepCommand b = eval(p, mode, -y, -yd, -1, 0.01, 0.1);
        EXPECT_EQ(a.status, b.status);
        EXPECT_EQ(a.clamped, b.clamped);
        EXPECT_DOUBLE_EQ(a.T, b.T);
        EXPECT_DOUBLE_EQ(a.F, -b.F);
        EXPECT_DOUBLE_EQ(a.step_size, -b.step_size);
        EXPECT_DOUBLE_EQ(a.at_exchange.y, -b.at_exchange.y);
      }
    }
  }
}

TEST(CaptureStepController, CrossingWaitsWithNominalStep) {
  const CaptureStepParams p = params();
  // Wrong side of the support foot.
  StepCommand c = eval(p, BalanceMode::timing_step, -0.01, 0.1, 1);
  EXPECT_EQ(c.status, CaptureStepCase::crossing);
  EXPECT_DOUBLE_EQ(c.T, p.crossing_wait_time);
  EXPECT_DOUBLE_EQ(c.step_size, p.nominal_step_size);
  // Right side but E > 0 moving inward: will cross the pivot. Left support mirrored.
  c = eval(p, BalanceMode::timing_step, -0.03, 0.5, -1);
  EXPECT_EQ(c.status, CaptureStepCase::crossing);
  EXPECT_DOUBLE_EQ(c.step_size, -p.nominal_step_size);
  // Just inside the zero-energy line (E < 0) is not crossing.
  EXPECT_EQ(eval(p, BalanceMode::timing_step, 0.03, -0.119, 1).status, CaptureStepCase::nominal);
}

TEST(CaptureStepController, OverdueStepsNow) {
  const CaptureStepParams p = params();
  const StepCommand c = eval(p, BalanceMode::timing_step, 0.08, 0.3, 1);
  EXPECT_EQ(c.status, CaptureStepCase::overdue);
  EXPECT_DOUBLE_EQ(c.T, 0.0);
  EXPECT_NEAR(c.F, std::sqrt(0.09 / 16 + p.alpha * p.alpha), 1e-15);
  EXPECT_NEAR(c.step_size, 0.08 + c.F, 1e-15);
}

TEST(CaptureStepController, StallingStepsAtTheApex) {
  const CaptureStepParams p = params();
  // Outside delta moving inward slowly: turns back before reaching delta.
  const LipState s{0.09, -0.1};
  ASSERT_LT(lip_orbital_energy(s, p.omega), lip_energy_of_apex(p.delta, p.omega));
  const StepCommand c = eval(p, BalanceMode::timing_step, s.y, s.ydot, 1);
  EXPECT_EQ(c.status, CaptureStepCase::stalling);
  EXPECT_NEAR(c.T, lip_time_to_apex(s, p.omega), 1e-15);
  EXPECT_NEAR(c.at_exchange.ydot, 0.0, 1e-12);
  EXPECT_NEAR(c.F, p.alpha, 1e-12);  // placed alpha beyond the CoM at rest: the apex is now
}

TEST(CaptureStepController, InvalidInputHoldsNominal) {
  const CaptureStepParams p = params();
  const StepCommand c = eval(p, BalanceMode::timing_step, std::nan(""), 0.0, 1);
  EXPECT_EQ(c.status, CaptureStepCase::invalid);
  EXPECT_TRUE(std::isfinite(c.T));
  EXPECT_DOUBLE_EQ(c.step_size, p.nominal_step_size);
}

TEST(CaptureStepController, StepSizeIsClampedAndReported) {
  const CaptureStepParams p = params();
  StepCommand c = eval(p, BalanceMode::timing_step, 0.05, 1.6, 1);
  EXPECT_TRUE(c.clamped);
  EXPECT_DOUBLE_EQ(c.step_size, p.max_step_size);
  EXPECT_NEAR(c.F, p.max_step_size - c.at_exchange.y, 1e-15);
  // A large learned correction cannot pull the feet closer than the minimum inner step.
  c = eval(p, BalanceMode::timing_step_learning, 0.05, -0.1, 1, 0.2);
  EXPECT_TRUE(c.clamped);
  EXPECT_DOUBLE_EQ(c.step_size, p.min_step_size);
  c = eval(p, BalanceMode::timing_step_learning, -0.05, 0.1, -1, 0.2);
  EXPECT_DOUBLE_EQ(c.step_size, -p.min_step_size);
}

TEST(CaptureStepController, ModesDifferAsSpecified) {
  const CaptureStepParams p = params();
  const double y = 0.05, yd = 0.25;
  const StepCommand ol = eval(p, BalanceMode::open_loop, y, yd, 1, 0.01, 0.1);
  EXPECT_EQ(ol.status, CaptureStepCase::open_loop);
  EXPECT_NEAR(ol.T, p.open_loop_step_time - 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(ol.step_size, p.nominal_step_size);
  EXPECT_DOUBLE_EQ(eval(p, BalanceMode::open_loop, y, yd, 1, 0, 5.0).T, 0.0);  // late: step now

  const StepCommand ti = eval(p, BalanceMode::timing, y, yd, 1, 0.01);
  const StepCommand ts = eval(p, BalanceMode::timing_step, y, yd, 1, 0.01);
  const StepCommand tl = eval(p, BalanceMode::timing_step_learning, y, yd, 1, 0.01);
  EXPECT_DOUBLE_EQ(ti.T, ts.T);
  EXPECT_DOUBLE_EQ(ti.T, tl.T);  // learning never changes the timing
  EXPECT_DOUBLE_EQ(ti.step_size, p.nominal_step_size);
  EXPECT_GT(ts.step_size, p.nominal_step_size);  // faster outward: wider step
  EXPECT_NEAR(tl.step_size, ts.step_size - 0.01, 1e-15);
}

// Closed loop at 1 kHz on the ideal LIP: after a lateral push, the capture step restores the
// nominal apex in one step (timing_step), while timing-only does not.
TEST(CaptureStepController, CaptureStepRecoversInOneStepOnIdealPlant) {
  const CaptureStepParams p = params();
  for (const double push : {-0.04, 0.2, 0.4}) {  // inward pushes beyond ~0.07 m/s cross
    for (const BalanceMode mode : {BalanceMode::timing, BalanceMode::timing_step}) {
      test::LipPlant plant{p.omega, 0.0, {p.delta, -exchange_speed(p)}, 1};
      const double dt = 1e-3;
      double t_in_step = 0.0;
      int steps = 0;
      bool pushed = false;
      double apex_after_capture = std::nan("");
      for (int i = 0; i < 10000 && steps < 4; ++i) {
        if (!pushed && steps == 1 && t_in_step > 0.05) {
          plant.s.ydot += plant.support_sign * push;  // > 0: away from the support foot
          pushed = true;
        }
        const StepCommand c = compute_capture_step(
            p, mode, {plant.s.y, plant.s.ydot, plant.support_sign, t_in_step, 0});
        if (c.status == CaptureStepCase::crossing) {
          // Timing alone keeps the nominal step: after a strong outward push the CoM then crosses
          // the next support foot (a point foot cannot stop it). The model step never does.
          ASSERT_EQ(mode, BalanceMode::timing) << push;
          break;
        }
        if (c.T < dt) {
          plant.propagate(c.T);
          plant.exchange(c.step_size);
          ++steps;
          t_in_step = 0.0;
          if (pushed && std::isnan(apex_after_capture)) {
            apex_after_capture = lip_apex_location(plant.s, p.omega) * plant.support_sign;
          }
        } else {
          plant.propagate(dt);
          t_in_step += dt;
        }
      }
      ASSERT_TRUE(pushed);
      if (mode == BalanceMode::timing_step) {
        EXPECT_NEAR(apex_after_capture, p.alpha, 1e-9) << push;
      } else if (!std::isnan(apex_after_capture)) {  // NaN: no apex, the CoM crosses the foot
        EXPECT_GT(std::abs(apex_after_capture - p.alpha), 0.002) << push;
      }
    }
  }
}

TEST(CaptureStepController, ZmpLimitMustStayInsideTheApex) {
  CaptureStepParams p = params();
  p.zmp_limit = p.alpha;
  EXPECT_NE(validate(p).find("zmp_limit"), std::string::npos);
  p.zmp_limit = -0.01;
  EXPECT_NE(validate(p).find("zmp_limit"), std::string::npos);
  p.zmp_limit = 0.02;
  EXPECT_EQ(validate(p), "");
}

// The state a push of `push` m/s (> 0: away from the support foot) leaves, `t` after the exchange.
LipState pushed_state(const CaptureStepParams& p, double t, double push) {
  LipState s = lip_propagate({p.delta, -exchange_speed(p)}, p.omega, t);
  s.ydot += push;
  return s;
}

// With a ZMP offset the foot can hold, a small push leaves the step nominal: T is the time left
// until 2 tau, and the CoM, pivoting about the offset, reaches delta then. Mirrored on the left.
TEST(CaptureStepController, ZmpOffsetAbsorbsASmallPushAndKeepsTheNominalTime) {
  CaptureStepParams p = params();
  p.zmp_limit = 0.02;
  const double tau = nominal_half_step_time(p);
  for (const double push : {-0.03, 0.03}) {
    const double t = 0.1;
    const LipState s = pushed_state(p, t, push);
    const StepCommand c = eval(p, BalanceMode::timing_step, s.y, s.ydot, 1, 0.0, t);
    ASSERT_EQ(c.status, CaptureStepCase::nominal) << push;
    EXPECT_LT(std::abs(c.zmp), p.zmp_limit) << push;
    EXPECT_GT(std::abs(c.zmp), 1e-4) << push;  // the push did need an offset
    EXPECT_NEAR(c.T, 2 * tau - t, 1e-9) << push;
    const LipState end = lip_propagate({s.y - c.zmp, s.ydot}, p.omega, c.T);
    EXPECT_NEAR(end.y + c.zmp, p.delta, 1e-9) << push;
    EXPECT_NEAR(c.at_exchange.y, p.delta, 1e-9) << push;
    const StepCommand m = eval(p, BalanceMode::timing_step, -s.y, -s.ydot, -1, 0.0, t);
    EXPECT_NEAR(m.zmp, -c.zmp, 1e-15);
    EXPECT_NEAR(m.T, c.T, 1e-15);
    EXPECT_NEAR(m.step_size, -c.step_size, 1e-15);
  }
  // The point foot, for comparison, changes the step time for the same push.
  p.zmp_limit = 0.0;
  const LipState s = pushed_state(p, 0.1, 0.03);
  const StepCommand c = eval(p, BalanceMode::timing_step, s.y, s.ydot, 1, 0.0, 0.1);
  EXPECT_EQ(c.zmp, 0.0);
  EXPECT_LT(c.T, 2 * tau - 0.1 - 0.01);
}

// A push beyond what the foot can hold saturates the offset at the bound; T and F are then the
// point-foot laws about the bound: the CoM reaches delta at T and the next apex lies at alpha.
TEST(CaptureStepController, ZmpOffsetSaturatesAndTheTimingTakesTheRest) {
  CaptureStepParams p = params();
  p.zmp_limit = 0.01;
  const double tau = nominal_half_step_time(p);
  const double t = 0.1;
  const LipState s = pushed_state(p, t, 0.3);
  const StepCommand c = eval(p, BalanceMode::timing_step, s.y, s.ydot, 1, 0.0, t);
  ASSERT_EQ(c.status, CaptureStepCase::nominal);
  EXPECT_DOUBLE_EQ(c.zmp, p.zmp_limit);  // pivot at the inner edge: it holds the CoM back
  EXPECT_LT(c.T, 2 * tau - t - 0.05);
  const LipState end = lip_propagate({s.y - c.zmp, s.ydot}, p.omega, c.T);
  EXPECT_NEAR(end.y + c.zmp, p.delta, 1e-9);
  EXPECT_NEAR(c.at_exchange.ydot, end.ydot, 1e-9);
  // The new foot puts the next apex at alpha (about the new foot's centre).
  const LipState about_new{end.y + c.zmp - c.step_size, end.ydot};
  EXPECT_NEAR(std::abs(lip_apex_location(about_new, p.omega)), p.alpha, 1e-9);
  // Over the last kZmpMinHorizon of the nominal time the offset fades to 0 (solved over that
  // horizon, clamped, scaled by the time left); past it the controller is the point foot's.
  p.zmp_limit = 0.04;
  // 50 ms before the exchange on the nominal orbit, a little faster than it.
  LipState m = lip_propagate({p.delta, exchange_speed(p)}, p.omega, -kZmpMinHorizon);
  m.ydot += 0.005;
  const double t_half = 2 * tau - 0.5 * kZmpMinHorizon;
  const double z_min_horizon = lip_zmp_to_reach(m, p.omega, p.delta, kZmpMinHorizon);
  ASSERT_LT(std::abs(z_min_horizon), p.zmp_limit);
  ASSERT_GT(std::abs(z_min_horizon), 1e-3);
  const StepCommand fading = eval(p, BalanceMode::timing_step, m.y, m.ydot, 1, 0.0, t_half);
  EXPECT_NEAR(fading.zmp, 0.5 * z_min_horizon, 1e-12);
  CaptureStepParams point = p;
  point.zmp_limit = 0.0;
  for (const double t_late : {2 * tau, 2 * tau + 0.2}) {
    const StepCommand late = eval(p, BalanceMode::timing_step, m.y, m.ydot, 1, 0.0, t_late);
    const StepCommand ref = eval(point, BalanceMode::timing_step, m.y, m.ydot, 1, 0.0, t_late);
    EXPECT_EQ(late.zmp, 0.0);
    EXPECT_EQ(late.T, ref.T);
    EXPECT_EQ(late.step_size, ref.step_size);
  }
}

// The stalling test and the time to apex are taken about the offset: a CoM beyond delta, moving
// in, that stalls about the foot centre turns back later, about a pivot nearer to it.
TEST(CaptureStepController, ZmpOffsetStallingIsJudgedAboutTheOffset) {
  CaptureStepParams p = params();
  p.zmp_limit = 0.02;
  const LipState m{0.06, -0.04};  // beyond delta = 0.055, slowly inward
  ASSERT_LT(lip_orbital_energy(m, p.omega), lip_energy_of_apex(p.delta, p.omega));
  const StepCommand c = eval(p, BalanceMode::timing_step, m.y, m.ydot, 1, 0.0, 0.05);
  ASSERT_EQ(c.status, CaptureStepCase::stalling);
  ASSERT_GT(c.zmp, 0.0);  // toward the CoM (here at the bound)
  EXPECT_NEAR(c.T, lip_time_to_apex({m.y - c.zmp, m.ydot}, p.omega), 1e-12);
  EXPECT_GT(std::abs(c.T - lip_time_to_apex(m, p.omega)), 1e-3);
}

// The open loop ignores the offset: no feedback, nothing predicted about a pivot.
TEST(CaptureStepController, ZmpOffsetLeavesTheOpenLoopAlone) {
  CaptureStepParams p = params();
  CaptureStepParams with = p;
  with.zmp_limit = 0.02;
  const StepCommand a = eval(p, BalanceMode::open_loop, 0.05, 0.2, 1, 0.0, 0.1);
  const StepCommand b = eval(with, BalanceMode::open_loop, 0.05, 0.2, 1, 0.0, 0.1);
  EXPECT_EQ(b.zmp, 0.0);
  EXPECT_EQ(a.T, b.T);
  EXPECT_EQ(a.at_exchange.y, b.at_exchange.y);
  EXPECT_EQ(a.at_exchange.ydot, b.at_exchange.ydot);
}

}  // namespace
}  // namespace capstep::control
