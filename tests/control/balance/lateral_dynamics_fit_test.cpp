#include "control/balance/lateral_dynamics_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/balance/allocation_probe.hpp"

namespace capstep::control {
namespace {

// An ideal LIP stepping on the spot (closed form): the fit finds k = +omega^2 about the sole.
TEST(LateralDynamicsFit, FindsTheInvertedPendulumOfAnIdealLip) {
  const double omega = 3.96, alpha = 0.05, delta = 0.07, dt = 0.001;
  const double tau = std::acosh(delta / alpha) / omega;
  LateralDynamicsFit fit(10);
  double t = 0.0;
  for (int step = 0; step < 20; ++step) {
    // Apex at tau into each step: y = alpha cosh(omega (s - tau)), mirrored frame.
    for (double s = 0.0; s < 2 * tau; s += dt, t += dt) {
      const double u = omega * (s - tau);
      fit.observe(alpha * std::cosh(u), alpha * omega * std::sinh(u), t);
    }
    fit.support_exchanged();
  }
  const LateralDynamics d = fit.result();
  ASSERT_GT(d.samples, 6000u);
  EXPECT_NEAR(d.k_1_s2, omega * omega, 0.01 * omega * omega);
  EXPECT_NEAR(d.centre_m, 0.0, 1e-4);
  EXPECT_GT(d.r2, 0.999);
}

// A CoM carried along a sinusoidal sway (position-controlled, not falling): k = -w^2 about the
// sway's centre, the sign a pendulum never has.
TEST(LateralDynamicsFit, FindsTheSpringOfADrivenSway) {
  const double w = 2 * M_PI / 0.86, c = 0.06, a = 0.02, dt = 0.001;
  LateralDynamicsFit fit(10);
  double t = 0.0;
  for (int step = 0; step < 20; ++step) {
    for (int i = 0; i < 430; ++i, t += dt)
      fit.observe(c + a * std::sin(w * t), a * w * std::cos(w * t), t);
    fit.support_exchanged();
  }
  const LateralDynamics d = fit.result();
  EXPECT_NEAR(d.k_1_s2, -w * w, 0.01 * w * w);
  EXPECT_NEAR(d.centre_m, c, 1e-4);
  EXPECT_GT(d.r2, 0.999);
}

// The samples next to an exchange are left out: velocity jumps there (garbage of 50 m/s) do not
// enter the fit, which still finds the pendulum of the samples in between.
TEST(LateralDynamicsFit, LeavesOutTheSamplesNextToAnExchange) {
  const double omega = 4.0;
  LateralDynamicsFit fit(5);
  double t = 0.0;
  for (int step = 0; step < 10; ++step) {
    for (int i = 0; i < 100; ++i, t += 0.001) {
      const double u = omega * (0.001 * i - 0.05);
      const double garbage = (i < 5 || i >= 95) ? 50.0 * (i % 2) : 0.0;
      fit.observe(0.05 * std::cosh(u), 0.05 * omega * std::sinh(u) + garbage, t);
    }
    fit.support_exchanged();
  }
  const LateralDynamics d = fit.result();
  // Per step: the first sample has no difference, 5 more after the exchange and 5 before it go.
  EXPECT_EQ(d.samples, 10u * (100u - 1u - 5u - 5u));
  EXPECT_NEAR(d.k_1_s2, omega * omega, 0.02 * omega * omega);
  EXPECT_GT(d.r2, 0.99);
}

// Double support is not fitted: there the CoM is driven by both legs (here a spring, k = -100),
// in single support it is the pendulum; with the double-support samples flagged the fit finds
// the pendulum alone.
TEST(LateralDynamicsFit, LeavesOutDoubleSupport) {
  const double omega = 3.96, dt = 0.001;
  LateralDynamicsFit fit(0), pooled(0);
  double t = 0.0;
  for (int step = 0; step < 10; ++step) {
    for (int i = 0; i < 400; ++i, t += dt) {
      const bool single = i >= 100;
      double y, yd;
      if (single) {
        const double u = omega * (dt * (i - 100) - 0.15);
        y = 0.05 * std::cosh(u);
        yd = 0.05 * omega * std::sinh(u);
      } else {
        y = 0.07 + 0.01 * std::sin(10.0 * dt * i);
        yd = 0.1 * std::cos(10.0 * dt * i);
      }
      fit.observe(y, yd, t, single);
      pooled.observe(y, yd, t);
    }
    fit.support_exchanged();
    pooled.support_exchanged();
  }
  const LateralDynamics d = fit.result(), p = pooled.result();
  EXPECT_EQ(d.samples, 10u * 299u);  // single support less its first sample (no difference yet)
  EXPECT_NEAR(d.k_1_s2, omega * omega, 0.01 * omega * omega);
  EXPECT_GT(d.r2, 0.999);
  EXPECT_LT(p.r2, 0.9);  // pooled, the two phases spoil each other
}

TEST(LateralDynamicsFit, NoFitWithoutSamples) {
  LateralDynamicsFit fit;
  EXPECT_EQ(fit.result().samples, 0u);
  fit.observe(0.05, 0.0, 0.0);
  fit.observe(0.05, 0.0, 0.001);
  EXPECT_EQ(fit.result().samples, 0u);
}

TEST(LateralDynamicsFit, ObserveDoesNotAllocate) {
  LateralDynamicsFit fit;
  capstep::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    fit.observe(0.05 + 1e-5 * i, 0.01, 0.001 * i);
    if (i % 100 == 99) fit.support_exchanged();
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace capstep::control
