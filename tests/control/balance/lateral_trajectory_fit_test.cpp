#include "control/balance/lateral_trajectory_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/balance/lateral_dynamics_fit.hpp"
#include "tests/control/balance/allocation_probe.hpp"

namespace capstep::control {
namespace {

constexpr double kOmega = 3.96, kAlpha = 0.05, kDelta = 0.07, kDt = 0.001;

// An ideal LIP stepping on the spot (closed form) about a pivot p, with an optional ripple and
// measurement noise; feeds both fits.
struct LipWalk {
  double pivot = 0.0, ripple_m = 0.0, ripple_hz = 7.0, noise_m = 0.0;
  template <class Sink>
  void run(Sink&& sink, int steps = 20) const {
    const double tau = std::acosh(kDelta / kAlpha) / kOmega;
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, noise_m > 0 ? noise_m : 1e-30);
    double t = 0.0;
    for (int step = 0; step < steps; ++step) {
      for (double s = 0.0; s < 2 * tau; s += kDt, t += kDt) {
        const double u = kOmega * (s - tau), wr = 2 * M_PI * ripple_hz;
        const double y = pivot + kAlpha * std::cosh(u) + ripple_m * std::sin(wr * t) +
                         (noise_m > 0 ? noise(rng) : 0.0);
        const double yd = kAlpha * kOmega * std::sinh(u) + ripple_m * wr * std::cos(wr * t);
        sink(y, yd, t);
      }
      sink.exchanged();
    }
  }
};

struct BothFits {
  LateralTrajectoryFit traj{20};
  LateralDynamicsFit diff{20};
  void operator()(double y, double yd, double t) {
    traj.observe(y, t);
    diff.observe(y, yd, t);
  }
  void exchanged() {
    traj.support_exchanged();
    diff.support_exchanged();
  }
};

TEST(LateralTrajectoryFit, RecoversTheIdealLipToOnePercent) {
  BothFits f;
  LipWalk{.pivot = 0.01}.run(f);
  const LateralTrajectory r = f.traj.result();
  EXPECT_EQ(r.segments, 20u);
  EXPECT_NEAR(r.c_1_s2, kOmega * kOmega, 0.01 * kOmega * kOmega);
  EXPECT_NEAR(r.pivot_m, 0.01, 1e-4);
  EXPECT_GT(r.r2, 0.999);
}

// The robot's CoM carries a rocking of the upper body (7 Hz, 0.5 mm) and sensor noise: the
// per-sample second difference sees 1 m/s^2 of ripple and explains little, the integrated fit
// still finds the pendulum: R^2 near 1 and C within 30 % (a ripple that is not whole cycles per
// step leaks into the curvature and trades C against p; 5-9 Hz measured: C 0.66-0.95 omega^2).
TEST(LateralTrajectoryFit, FindsThePendulumUnderARippleTheSecondDifferenceCannot) {
  BothFits f;
  LipWalk{.ripple_m = 0.0005, .noise_m = 0.0002}.run(f, 40);
  const LateralTrajectory r = f.traj.result();
  EXPECT_NEAR(r.c_1_s2, kOmega * kOmega, 0.3 * kOmega * kOmega);
  EXPECT_NEAR(r.pivot_m, 0.0, 0.01);
  EXPECT_GT(r.r2, 0.95);
  EXPECT_LT(f.diff.result().r2, 0.1);
}

// A CoM carried along a sinusoidal sway (position-controlled, not falling): C = -w^2 about the
// sway's centre, the sign a pendulum never has.
TEST(LateralTrajectoryFit, FindsTheSpringOfADrivenSway) {
  const double w = 2 * M_PI / 0.86, c = 0.06, a = 0.02;
  LateralTrajectoryFit fit(20);
  double t = 0.0;
  for (int step = 0; step < 20; ++step) {
    for (int i = 0; i < 430; ++i, t += kDt) fit.observe(c + a * std::sin(w * t), t);
    fit.support_exchanged();
  }
  const LateralTrajectory r = fit.result();
  EXPECT_NEAR(r.c_1_s2, -w * w, 0.01 * w * w);
  EXPECT_NEAR(r.pivot_m, c, 1e-4);
  EXPECT_GT(r.r2, 0.999);
}

// Double support ends a segment and is not fitted: a spring there does not spoil the pendulum.
TEST(LateralTrajectoryFit, LeavesOutDoubleSupport) {
  LateralTrajectoryFit fit(5);
  double t = 0.0;
  for (int step = 0; step < 10; ++step) {
    for (int i = 0; i < 400; ++i, t += kDt) {
      const bool single = i >= 100;
      const double y = single ? 0.05 * std::cosh(kOmega * (kDt * (i - 100) - 0.15))
                              : 0.07 + 0.01 * std::sin(10.0 * kDt * i);
      fit.observe(y, t, single);
    }
    fit.support_exchanged();
  }
  const LateralTrajectory r = fit.result();
  EXPECT_EQ(r.segments, 10u);
  EXPECT_EQ(r.samples, 10u * (300u - 2u * 5u));
  EXPECT_NEAR(r.c_1_s2, kOmega * kOmega, 0.01 * kOmega * kOmega);
}

TEST(LateralTrajectoryFit, NoFitFromTooShortSegments) {
  LateralTrajectoryFit fit(20);
  for (int i = 0; i < 40; ++i) fit.observe(0.05 + 1e-4 * i * i, 0.001 * i);
  fit.support_exchanged();
  EXPECT_EQ(fit.result().segments, 0u);
  EXPECT_EQ(fit.result().samples, 0u);
}

TEST(LateralTrajectoryFit, ObserveDoesNotAllocateAndCountsOverlongSegments) {
  LateralTrajectoryFit fit(5, 200);
  capstep::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    fit.observe(0.05 + 1e-5 * i, 0.001 * i);
    if (i % 250 == 249) fit.support_exchanged();
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(fit.dropped_samples(), 4u * 50u);
}

}  // namespace
}  // namespace capstep::control
