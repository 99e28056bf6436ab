#include "control/gait/simple_leg_ik.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace capstep::control {
namespace {

TEST(SimpleLegIk, ForwardOfInverseIsIdentityAndTheSoleStaysFlat) {
  const SimpleLegIk ik(0.28, 0.28, 0.04);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.1, 0.1), uy(-0.08, 0.08), uz(-0.58, -0.40),
      uyaw(-0.4, 0.4);
  for (int i = 0; i < 500; ++i) {
    FootTarget t;
    t.p_hip_sole = {ux(rng), uy(rng), uz(rng)};
    t.yaw = uyaw(rng);
    LegAngles q{};
    ASSERT_TRUE(ik.solve(GaitLeg::left, t, q));
    const auto p = ik.sole_position(q);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], t.p_hip_sole[k], 1e-12);
    EXPECT_NEAR(q[2] + q[3] + q[4], 0.0, 1e-12);  // pitch chain sums to a flat sole
    EXPECT_NEAR(q[1] + q[5], 0.0, 1e-12);         // roll chain too
    EXPECT_GT(q[3], 0.0);                         // knee flexes forward
  }
}

TEST(SimpleLegIk, OutOfReachIsReportedAndClamped) {
  const SimpleLegIk ik(0.28, 0.28, 0.04);
  FootTarget t;
  t.p_hip_sole = {0.0, 0.0, -0.7};
  LegAngles q{};
  EXPECT_FALSE(ik.solve(GaitLeg::right, t, q));
  EXPECT_NEAR(ik.sole_position(q)[2], -0.60, 1e-9);  // straight leg plus the sole
}

}  // namespace
}  // namespace capstep::control
