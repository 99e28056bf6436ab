// The paper's identification procedure on an ideal LIP walker whose true alpha and delta are known.
#include "control/balance/alpha_delta_identifier.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/balance/capture_step_controller.hpp"
#include "tests/control/balance/allocation_probe.hpp"
#include "tests/control/balance/lip_plant.hpp"

namespace capstep::control {
namespace {

TEST(AlphaDeltaIdentifier, RecoversAlphaAndDeltaOfAPeriodicLipGait) {
  CaptureStepParams p;
  p.omega = 3.69;
  p.alpha = 0.057;
  p.delta = 0.083;
  p.nominal_step_size = 0.166;
  p.min_step_size = 0.1;
  p.max_step_size = 0.4;
  const double v = p.omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha);
  test::LipPlant plant{p.omega, 0.0, {p.delta, -v}, 1};
  AlphaDeltaIdentifier id(2);
  const double dt = 0.001;
  double t = 0.0;
  capstep::test::AllocationScope scope;
  // The model-based gait holds the nominal orbit: a periodic gait with known alpha and delta.
  while (id.steps() < 30) {
    const int l = plant.support_sign;
    id.observe(l * plant.s.y, l * plant.s.ydot, t);
    const StepCommand c =
        compute_capture_step(p, BalanceMode::timing_step, {plant.s.y, plant.s.ydot, l});
    if (c.T < dt) {  // exchange exactly at T: the walker is exactly periodic
      plant.propagate(c.T);
      t += c.T;
      id.observe(l * plant.s.y, l * plant.s.ydot, t);
      plant.exchange(c.step_size);
      id.support_exchanged();
    } else {
      plant.propagate(dt);
      t += dt;
    }
  }
  EXPECT_EQ(scope.allocations(), 0u);
  const AlphaDeltaEstimate e = id.estimate();
  EXPECT_EQ(e.apex.n, 28u);  // steps 2..29 (0 and 1 skipped)
  EXPECT_EQ(e.delta_out.n, 28u);
  EXPECT_NEAR(e.alpha, p.alpha, 2e-4);
  EXPECT_NEAR(e.delta_out.mean, p.delta, 1e-9);
  EXPECT_NEAR(e.delta_in.mean, p.delta, 2e-4);  // first sample, up to 1 ms into the step
  EXPECT_NEAR(e.delta, p.delta, 1e-4);
  EXPECT_NEAR(e.step_time.mean, 2 * nominal_half_step_time(p), 1e-9);
  EXPECT_LT(e.apex.stddev(), 1e-5);
}

TEST(AlphaDeltaIdentifier, RunningStats) {
  RunningStats s;
  for (const double x : {1.0, 2.0, 3.0, 4.0}) s.add(x);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev(), std::sqrt(5.0 / 3.0), 1e-15);
}

}  // namespace
}  // namespace capstep::control
