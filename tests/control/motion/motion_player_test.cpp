// The keyframe player: reaches every keyframe, keeps unlisted joints, applies the stiffness, takes
// a keyframe's duration or the fastest time the bounds allow; and, the property, on random
// keyframes and bounds it never exceeds a velocity or an acceleration bound (finite differences of
// the goals it writes at 1 kHz, across keyframe boundaries too).
#include "control/motion/motion_player.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/motion/trapezoid.hpp"

namespace capstep::control {
namespace {

using Pose = MotionPlayer::Pose;

Motion make_motion(std::size_t dof, double v, double a) {
  Motion m;
  m.dof = dof;
  for (std::size_t j = 0; j < dof; ++j)
    m.max_velocity_rad_s[j] = v, m.max_acceleration_rad_s2[j] = a;
  return m;
}

Keyframe frame(std::initializer_list<std::pair<std::size_t, double>> q, double duration_s) {
  Keyframe k;
  for (auto [j, v] : q) k.q_rad[j] = v, k.sets_q[j] = true;
  k.duration_s = duration_s;
  return k;
}

TEST(MotionPlayer, ReachesEachKeyframeInItsDurationAndKeepsUnlistedJoints) {
  Motion m = make_motion(3, 4.0, 40.0);
  m.keyframes.push_back(frame({{0, 1.0}}, 1.0));
  Keyframe second = frame({{1, -0.5}}, 0.5);
  second.stiffness[2] = 0.3, second.sets_stiffness[2] = true;
  second.hold_s = 0.2;
  m.keyframes.push_back(second);
  Pose q0{}, s0{};
  q0[2] = 0.25;
  s0.fill(1.0);
  MotionPlayer p;
  p.start(m, q0, s0);
  ActuatorCommand out;
  const double dt = 1e-3;
  for (int i = 0; i < 999; ++i) p.step(dt, out);  // t = 0.999: the first keyframe nearly reached
  EXPECT_NEAR(out.q_goal_rad[0], 1.0, 1e-4);
  EXPECT_EQ(p.keyframe(), 0U);
  EXPECT_NEAR(out.q_goal_rad[1], 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(out.q_goal_rad[2], 0.25) << "a joint no keyframe sets keeps its goal";
  EXPECT_DOUBLE_EQ(out.stiffness[2], 1.0);
  p.step(dt, out);
  p.step(dt, out);
  EXPECT_EQ(p.keyframe(), 1U);
  EXPECT_DOUBLE_EQ(out.stiffness[2], 0.3) << "the keyframe's stiffness applies from its start";
  EXPECT_DOUBLE_EQ(out.q_goal_rad[0], 1.0) << "joint 0 keeps the first keyframe's goal";
  for (int i = 0; i < 599; ++i) p.step(dt, out);  // 0.5 s move + 0.2 s hold, minus 0.1
  EXPECT_TRUE(p.playing()) << "still holding";
  EXPECT_NEAR(out.q_goal_rad[1], -0.5, 1e-9);
  for (int i = 0; i < 200; ++i) p.step(dt, out);
  EXPECT_FALSE(p.playing());
  EXPECT_NEAR(p.elapsed_s(), 1.7, 1.5e-3) << "1 s + 0.5 s + 0.2 s hold";
  EXPECT_TRUE(out.torque_enable);
  EXPECT_EQ(out.joint_count, 3U);
}

TEST(MotionPlayer, AKeyframeTooShortForTheBoundsTakesTheFastestTime) {
  Motion m = make_motion(2, 2.0, 10.0);
  m.keyframes.push_back(frame({{0, 1.0}, {1, 0.1}}, 0.05));  // fastest for 1 rad: 0.5 + 0.2 s
  Pose q0{}, s0{};
  MotionPlayer p;
  p.start(m, q0, s0);
  ActuatorCommand out;
  int n = 0;
  while (p.step(1e-3, out)) ++n;
  EXPECT_NEAR(n * 1e-3, fastest_time(1.0, 2.0, 10.0), 1.5e-3);
  EXPECT_DOUBLE_EQ(out.q_goal_rad[0], 1.0);
  EXPECT_DOUBLE_EQ(out.q_goal_rad[1], 0.1);
}

TEST(Trapezoid, InTimeCoversTheDistanceInExactlyThatTime) {
  const Trapezoid t = plan_in_time(0.8, 2.0, 1.0, 5.0);
  EXPECT_DOUBLE_EQ(t.duration_s, 2.0);
  EXPECT_NEAR(t.path(2.0 - 1e-12), 0.8, 1e-9);
  EXPECT_NEAR(t.path(1.0), 0.4, 1e-12) << "symmetric";
  EXPECT_LE(t.peak_v, 1.0);
  const Trapezoid f = plan_in_time(0.8, 0.1, 1.0, 5.0);  // too short: the fastest
  EXPECT_NEAR(f.duration_s, fastest_time(0.8, 1.0, 5.0), 1e-12);
}

// The property: random motions (random bounds per joint, random targets, durations that are
// sometimes too short, fastest keyframes, holds), sampled at 1 kHz, never exceed a bound.
TEST(MotionPlayerProperty, RandomKeyframesNeverExceedAVelocityOrAccelerationBound) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double dt = 1e-3;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t dof = 1 + rng() % 24;
    Motion m;
    m.dof = dof;
    for (std::size_t j = 0; j < dof; ++j) {
      m.max_velocity_rad_s[j] = 0.2 + 6.0 * u(rng);
      m.max_acceleration_rad_s2[j] = 1.0 + 80.0 * u(rng);
    }
    const int frames = 1 + static_cast<int>(rng() % 6);
    for (int f = 0; f < frames; ++f) {
      Keyframe k;
      for (std::size_t j = 0; j < dof; ++j) {
        if (u(rng) < 0.7) k.q_rad[j] = -2.0 + 4.0 * u(rng), k.sets_q[j] = true;
        if (u(rng) < 0.2) k.stiffness[j] = u(rng), k.sets_stiffness[j] = true;
      }
      k.duration_s = u(rng) < 0.3 ? 0.0 : 2.0 * u(rng);
      k.hold_s = u(rng) < 0.5 ? 0.0 : 0.3 * u(rng);
      m.keyframes.push_back(k);
    }
    Pose q0{}, s0{};
    for (std::size_t j = 0; j < dof; ++j) q0[j] = -1.0 + 2.0 * u(rng), s0[j] = 1.0;
    MotionPlayer p;
    p.start(m, q0, s0);
    Pose prev = q0, prev2 = q0;  // at rest before the start
    ActuatorCommand out;
    double worst_v = 0.0, worst_a = 0.0;  // as a fraction of the bound
    for (int i = 0; i < 200000; ++i) {
      const bool more = p.step(dt, out);
      for (std::size_t j = 0; j < dof; ++j) {
        const double q = out.q_goal_rad[j];
        worst_v = std::max(worst_v, std::abs(q - prev[j]) / dt / m.max_velocity_rad_s[j]);
        worst_a = std::max(worst_a, std::abs(q - 2 * prev[j] + prev2[j]) / (dt * dt) /
                                        m.max_acceleration_rad_s2[j]);
        prev2[j] = prev[j];
        prev[j] = q;
      }
      if (!more) break;
    }
    ASSERT_FALSE(p.playing()) << "trial " << trial;
    EXPECT_LE(worst_v, 1.0 + 1e-6) << "trial " << trial;
    EXPECT_LE(worst_a, 1.0 + 1e-6) << "trial " << trial;
    for (std::size_t j = 0; j < dof; ++j) {  // ends at the last keyframe that set each joint
      double expect = q0[j];
      for (const Keyframe& k : m.keyframes)
        if (k.sets_q[j]) expect = k.q_rad[j];
      EXPECT_NEAR(out.q_goal_rad[j], expect, 1e-9) << "trial " << trial << " joint " << j;
    }
  }
}

}  // namespace
}  // namespace capstep::control
