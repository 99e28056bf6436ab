// The linear motion model against its closed form: the sample mean of many draws is the
// noise-free composition, and the spread of each component is base + gain . |u|.
#include "control/localization/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capstep::control {
namespace {

TEST(MotionModel, MeanAndSpreadMatchTheClosedForm) {
  MotionNoise noise;
  noise.base_std = {0.01, 0.02, 0.01};
  noise.gain = {{{0.2, 0.05, 0.02}, {0.05, 0.3, 0.02}, {0.1, 0.1, 0.2}}};
  const OdometryIncrement u{0.10, -0.04, 0.05};
  const auto expected_std = motion_noise_std(noise, u);
  EXPECT_NEAR(expected_std[0], 0.01 + 0.2 * 0.10 + 0.05 * 0.04 + 0.02 * 0.05, 1e-15);
  EXPECT_NEAR(expected_std[2], 0.01 + 0.1 * 0.10 + 0.1 * 0.04 + 0.2 * 0.05, 1e-15);

  // From theta = 0 the field axes are the robot's, so x' - x is dx~ itself.
  FilterRng rng(7);
  const int n = 40000;
  double sum[3] = {0, 0, 0}, sum_sq[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    FieldPose p{1.0, 2.0, 0.0};
    sample_motion(noise, u, p, rng);
    const double d[3] = {p.x_m - 1.0, p.y_m - 2.0, p.theta_rad};
    for (int k = 0; k < 3; ++k) {
      sum[k] += d[k];
      sum_sq[k] += d[k] * d[k];
    }
  }
  const double mean[3] = {sum[0] / n, sum[1] / n, sum[2] / n};
  EXPECT_NEAR(mean[0], u.dx_m, 4.0 * expected_std[0] / std::sqrt(n));
  EXPECT_NEAR(mean[1], u.dy_m, 4.0 * expected_std[1] / std::sqrt(n));
  EXPECT_NEAR(mean[2], u.dtheta_rad, 4.0 * expected_std[2] / std::sqrt(n));
  for (int k = 0; k < 3; ++k) {
    const double sd = std::sqrt(sum_sq[k] / n - mean[k] * mean[k]);
    EXPECT_NEAR(sd, expected_std[k], 0.03 * expected_std[k]) << "component " << k;
  }
}

TEST(MotionModel, IncrementsTurnWithTheHeadingAndChain) {
  const FieldPose p = compose({1.0, 1.0, std::numbers::pi / 2}, {0.5, 0.2, 0.1});
  EXPECT_NEAR(p.x_m, 1.0 - 0.2, 1e-12);
  EXPECT_NEAR(p.y_m, 1.0 + 0.5, 1e-12);
  EXPECT_NEAR(p.theta_rad, std::numbers::pi / 2 + 0.1, 1e-12);
  const OdometryIncrement a{0.3, 0.0, std::numbers::pi / 2}, b{0.2, 0.1, 0.0};
  const FieldPose start{-1.0, 0.5, 0.3};
  const FieldPose two = compose(compose(start, a), b), one = compose(start, chain(a, b));
  EXPECT_NEAR(two.x_m, one.x_m, 1e-12);
  EXPECT_NEAR(two.y_m, one.y_m, 1e-12);
  EXPECT_NEAR(two.theta_rad, one.theta_rad, 1e-12);
}

TEST(MotionModel, IncrementBetweenTwoOdometryPosesComposesBack) {
  // Facing +y at (1, 1), then at (0.8, 1.5) turned 0.1 rad further: 0.5 m forward, 0.2 m left.
  const FieldPose from{1.0, 1.0, std::numbers::pi / 2}, to{0.8, 1.5, std::numbers::pi / 2 + 0.1};
  const OdometryIncrement u = increment_between(from, to);
  EXPECT_NEAR(u.dx_m, 0.5, 1e-12);
  EXPECT_NEAR(u.dy_m, 0.2, 1e-12);
  EXPECT_NEAR(u.dtheta_rad, 0.1, 1e-12);
  // Across the +-pi seam the turn stays small.
  const OdometryIncrement w = increment_between({0.0, 0.0, 3.1}, {0.0, 0.0, -3.1});
  EXPECT_NEAR(w.dtheta_rad, 2.0 * std::numbers::pi - 6.2, 1e-12);
}

}  // namespace
}  // namespace capstep::control
