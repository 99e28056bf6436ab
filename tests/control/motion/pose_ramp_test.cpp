// The pose ramp: starts where it is, ends at the target, all joints together, never faster or
// accelerating harder than the limits (finite differences of the sampled poses), and its duration
// is the closed form of a trapezoid (or a triangle for a short way).
#include "control/motion/pose_ramp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace capstep::control {
namespace {

using Pose = PoseRamp::Pose;

struct Probe {
  double max_v = 0.0, max_a = 0.0;
};

Probe probe(const PoseRamp& ramp, std::size_t dof, double dt) {
  Probe p;
  Pose prev{}, prev2{}, q{};
  ramp.sample(0.0, prev2);
  ramp.sample(dt, prev);
  for (double t = 2 * dt; t <= ramp.duration_s() + 3 * dt; t += dt) {
    ramp.sample(t, q);
    for (std::size_t j = 0; j < dof; ++j) {
      p.max_v = std::max(p.max_v, std::abs(q[j] - prev[j]) / dt);
      p.max_a = std::max(p.max_a, std::abs(q[j] - 2 * prev[j] + prev2[j]) / (dt * dt));
    }
    prev2 = prev;
    prev = q;
  }
  return p;
}

TEST(PoseRamp, LongMoveIsATrapezoidWithinTheLimits) {
  Pose from{}, to{};
  from[0] = 0.0, to[0] = 1.2;   // the longest way
  from[1] = 0.5, to[1] = -0.1;  // half of it, the other way
  from[2] = 0.3, to[2] = 0.3;   // not moving
  PoseRamp ramp;
  ramp.plan(from, to, 3, {0.5, 2.0});
  EXPECT_NEAR(ramp.duration_s(), 1.2 / 0.5 + 0.5 / 2.0, 1e-12);
  Pose q{};
  q[3] = 42.0;
  ramp.sample(0.0, q);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(q[1], 0.5);
  EXPECT_DOUBLE_EQ(q[3], 42.0) << "joints past dof are not touched";
  ramp.sample(ramp.duration_s() / 2, q);  // halfway in time is halfway in space (symmetry)
  EXPECT_NEAR(q[0], 0.6, 1e-12);
  EXPECT_NEAR(q[1], 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(q[2], 0.3);
  ramp.sample(ramp.duration_s() + 1.0, q);
  EXPECT_DOUBLE_EQ(q[0], 1.2);
  EXPECT_DOUBLE_EQ(q[1], -0.1);
  EXPECT_TRUE(ramp.finished(ramp.duration_s()));
  EXPECT_FALSE(ramp.finished(ramp.duration_s() - 1e-3));
  const Probe p = probe(ramp, 3, 1e-3);
  EXPECT_LE(p.max_v, 0.5 + 1e-9);
  EXPECT_GT(p.max_v, 0.49);  // it does reach the top speed
  EXPECT_LE(p.max_a, 2.0 + 1e-6);
  EXPECT_GT(p.max_a, 1.9);
}

TEST(PoseRamp, ShortMoveIsATriangle) {
  Pose from{}, to{};
  to[0] = -0.05;  // below v^2 / a = 0.125
  PoseRamp ramp;
  ramp.plan(from, to, 1, {0.5, 2.0});
  EXPECT_NEAR(ramp.duration_s(), 2.0 * std::sqrt(0.05 / 2.0), 1e-12);
  const Probe p = probe(ramp, 1, 1e-4);
  EXPECT_LT(p.max_v, 0.5);
  EXPECT_NEAR(p.max_v, std::sqrt(2.0 * 0.05), 1e-3);
  EXPECT_LE(p.max_a, 2.0 + 1e-6);
}

TEST(PoseRamp, NoWayTakesNoTime) {
  Pose from{};
  from[0] = 0.7;
  PoseRamp ramp;
  ramp.plan(from, from, 1, {0.5, 2.0});
  EXPECT_DOUBLE_EQ(ramp.duration_s(), 0.0);
  Pose q{};
  ramp.sample(0.0, q);
  EXPECT_DOUBLE_EQ(q[0], 0.7);
  EXPECT_TRUE(ramp.finished(0.0));
}

}  // namespace
}  // namespace capstep::control
