#include "control/gait/walk_velocity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace capstep::control {
namespace {

WalkLimits limits() { return WalkLimits{0.2, 0.1, 0.5, 0.2, 1.0}; }

TEST(WalkVelocity, ClampsToTheSpeedsAndZeroesNonFinite) {
  const WalkVelocity v = clamp_to_limits(limits(), {0.5, -0.3, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_DOUBLE_EQ(v.v_x, 0.2);
  EXPECT_DOUBLE_EQ(v.v_y, -0.1);
  EXPECT_DOUBLE_EQ(v.omega_z, 0.0);
}

TEST(WalkVelocity, RampReachesTheTargetAtTheBoundedAccelerations) {
  const WalkLimits l = limits();
  WalkVelocity v{};
  const WalkVelocity target{0.2, -0.1, 0.5};
  const double dt = 0.001;
  double t_x = -1.0, t_w = -1.0;
  for (int i = 1; i <= 2000; ++i) {
    const WalkVelocity next = ramp_toward(l, v, target, dt);
    EXPECT_LE(std::abs(next.v_x - v.v_x), l.max_acceleration * dt + 1e-15);
    EXPECT_LE(std::abs(next.v_y - v.v_y), l.max_acceleration * dt + 1e-15);
    EXPECT_LE(std::abs(next.omega_z - v.omega_z), l.max_angular_acceleration * dt + 1e-15);
    v = next;
    if (t_x < 0.0 && v.v_x == target.v_x) t_x = i * dt;
    if (t_w < 0.0 && v.omega_z == target.omega_z) t_w = i * dt;
  }
  // 0.2 m/s at 0.2 m/s^2 takes 1 s; 0.5 rad/s at 1 rad/s^2 takes 0.5 s.
  EXPECT_NEAR(t_x, 1.0, 2e-3);
  EXPECT_NEAR(t_w, 0.5, 2e-3);
  EXPECT_DOUBLE_EQ(v.v_y, -0.1);
}

TEST(WalkVelocity, ATargetBeyondTheLimitsIsRampedToTheLimit) {
  WalkVelocity v{};
  for (int i = 0; i < 5000; ++i) v = ramp_toward(limits(), v, {9.0, 0.0, -9.0}, 0.001);
  EXPECT_DOUBLE_EQ(v.v_x, 0.2);
  EXPECT_DOUBLE_EQ(v.omega_z, -0.5);
}

TEST(WalkVelocity, RejectsBadLimitsNamingTheField) {
  WalkLimits l = limits();
  l.max_acceleration = 0.0;
  EXPECT_NE(validate(l).find("max_acceleration"), std::string::npos);
  l = limits();
  l.max_turn_rate = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(l).find("max_turn_rate"), std::string::npos);
  EXPECT_TRUE(validate(limits()).empty());
}

}  // namespace
}  // namespace capstep::control
