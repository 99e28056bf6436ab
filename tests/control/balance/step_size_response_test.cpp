// The step-size response the paper's learner assumes, on an ideal LIP walker stepping open-loop.
#include "control/balance/step_size_response.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/balance/alpha_delta_identifier.hpp"
#include "tests/control/balance/lip_plant.hpp"

namespace capstep::control {
namespace {

// Open-loop stepping of an ideal LIP: fixed step time T and step size S, started on its periodic
// orbit at an exchange; returns the identified alpha.
double identified_alpha(double omega, double T, double S) {
  const double alpha = 0.5 * S / std::cosh(0.5 * omega * T);
  test::LipPlant plant{omega, 0.0, {0.5 * S, -alpha * omega * std::sinh(0.5 * omega * T)}, 1};
  AlphaDeltaIdentifier id(2);
  const double dt = 0.001;
  double t = 0.0;
  while (id.steps() < 10) {
    double left = T;
    while (left > 0.0) {
      const int l = plant.support_sign;
      id.observe(l * plant.s.y, l * plant.s.ydot, t);
      const double h = std::min(dt, left);
      plant.propagate(h);
      t += h;
      left -= h;
    }
    const int l = plant.support_sign;
    id.observe(l * plant.s.y, l * plant.s.ydot, t);
    plant.exchange(l * S);
    id.support_exchanged();
  }
  return id.estimate().alpha;
}

TEST(StepSizeResponse, LipApexSlopeMatchesTheIdentifiedOpenLoopOrbits) {
  const double omega = 3.96, T = 0.431;
  const double S[] = {0.14, 0.16, 0.18, 0.20};
  double a[4];
  for (int i = 0; i < 4; ++i) a[i] = identified_alpha(omega, T, S[i]);
  const LineFit f = fit_line(S, a, 4);
  EXPECT_EQ(f.n, 4u);
  // 1 / (2 cosh(0.8534)) = 0.3605; the identifier's interpolated apex is exact to ~1e-6 m.
  EXPECT_NEAR(lip_apex_per_step_size(omega, T), 0.3605, 1e-4);
  EXPECT_NEAR(f.slope, lip_apex_per_step_size(omega, T), 1e-3);
  EXPECT_NEAR(f.intercept, 0.0, 2e-4);  // alpha is proportional to S
  EXPECT_GT(f.slope, 0.0);              // the sign the learning rule relies on
}

TEST(StepSizeResponse, FitLineGivesSlopeInterceptAndStandardErrorAndRefusesWithoutASlope) {
  const double x[] = {1.0, 2.0, 4.0}, y[] = {1.5, 1.0, 0.0};
  const LineFit f = fit_line(x, y, 3);
  EXPECT_NEAR(f.slope, -0.5, 1e-15);
  EXPECT_NEAR(f.intercept, 2.0, 1e-15);
  EXPECT_NEAR(f.slope_se, 0.0, 1e-15);  // on the line
  // Off the line: slope 0.9, intercept -0.1, residuals 0.1 0.2 -0.7 0.4, se = sqrt(0.7 / 2 / 5).
  const double x4[] = {0.0, 1.0, 2.0, 3.0}, y4[] = {0.0, 1.0, 1.0, 3.0};
  const LineFit g = fit_line(x4, y4, 4);
  EXPECT_NEAR(g.slope, 0.9, 1e-14);
  EXPECT_NEAR(g.intercept, -0.1, 1e-14);
  EXPECT_NEAR(g.slope_se, std::sqrt(0.07), 1e-14);
  EXPECT_TRUE(std::isnan(fit_line(x, y, 2).slope_se));  // two points: no residual
  const double same[] = {0.16, 0.16};
  EXPECT_THROW(fit_line(same, y, 2), std::invalid_argument);
  EXPECT_THROW(fit_line(x, y, 1), std::invalid_argument);
}

}  // namespace
}  // namespace capstep::control
