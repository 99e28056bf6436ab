// The demo behaviour: stands stand_s once the controller runs, then walks;
// pushes only while walking, spaced within the configured interval, impulses
// within the bound; the same seed gives the same pushes; a controller that
// stops running (shutdown) puts it back to standing.
#include "control/behavior/demo_behavior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace capstep::control {
namespace {

constexpr double kDt = 0.02;

struct Push {
  double t_s, impulse_n_s;
};

std::vector<Push> run_pushes(DemoBehavior &b, double until_s) {
  std::vector<Push> pushes;
  for (double t = 0.0; t < until_s; t += kDt) {
    const DemoBehaviorOutput out = b.update({t, true});
    if (out.push)
      pushes.push_back({t, out.impulse_n_s});
  }
  return pushes;
}

TEST(DemoBehavior, StandsUntilStandSecondsAfterTheControllerRunsThenWalks) {
  DemoBehaviorConfig c;
  c.stand_s = 1.5;
  DemoBehavior b(c);
  // Starting up: not running for 2 s; standing throughout.
  for (double t = 0.0; t < 2.0; t += kDt)
    EXPECT_EQ(b.update({t, false}).mode, RobotMode::stand);
  double walk_at = -1.0;
  for (double t = 2.0; t < 5.0 && walk_at < 0.0; t += kDt)
    if (b.update({t, true}).mode == RobotMode::walk)
      walk_at = t;
  EXPECT_NEAR(walk_at, 3.5, kDt + 1e-9);
  // Shutting down: back to standing at once.
  EXPECT_EQ(b.update({6.0, false}).mode, RobotMode::stand);
}

TEST(DemoBehavior, WithoutWalkItKeepsStandingAndNeverPushes) {
  DemoBehaviorConfig c;
  c.walk = false;
  c.pushes = true;
  DemoBehavior b(c);
  for (double t = 0.0; t < 30.0; t += kDt) {
    const DemoBehaviorOutput out = b.update({t, true});
    EXPECT_EQ(out.mode, RobotMode::stand);
    EXPECT_FALSE(out.push);
  }
}

TEST(DemoBehavior, PushesWhileWalkingWithinTheIntervalAndTheImpulseBound) {
  DemoBehaviorConfig c;
  c.stand_s = 1.0;
  c.pushes = true;
  c.push_interval_min_s = 2.0;
  c.push_interval_max_s = 4.0;
  c.max_impulse_n_s = 7.0;
  c.first_push_delay_s = 3.0;
  DemoBehavior b(c);
  const std::vector<Push> pushes = run_pushes(b, 120.0);
  ASSERT_GE(pushes.size(), 25U);
  EXPECT_GE(pushes.front().t_s, 1.0 + 3.0 + 2.0 - kDt)
      << "first push after the walk + delay";
  EXPECT_LE(pushes.front().t_s, 1.0 + 3.0 + 4.0 + kDt);
  bool both_signs[2] = {false, false};
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    EXPECT_LE(std::abs(pushes[i].impulse_n_s), 7.0);
    both_signs[pushes[i].impulse_n_s > 0.0 ? 1 : 0] = true;
    if (i == 0)
      continue;
    const double gap = pushes[i].t_s - pushes[i - 1].t_s;
    EXPECT_GE(gap, 2.0 - kDt) << "push " << i;
    EXPECT_LE(gap, 4.0 + kDt) << "push " << i;
  }
  EXPECT_TRUE(both_signs[0] && both_signs[1]) << "pushes to both sides";
}

TEST(DemoBehavior, TheSameSeedGivesTheSamePushesAnotherSeedOthers) {
  DemoBehaviorConfig c;
  c.pushes = true;
  DemoBehavior a(c), b(c);
  c.seed = 2;
  DemoBehavior other(c);
  const auto pa = run_pushes(a, 60.0), pb = run_pushes(b, 60.0),
             po = run_pushes(other, 60.0);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].t_s, pb[i].t_s);
    EXPECT_EQ(pa[i].impulse_n_s, pb[i].impulse_n_s);
  }
  ASSERT_FALSE(po.empty());
  EXPECT_NE(pa.front().impulse_n_s, po.front().impulse_n_s);
}

} // namespace
} // namespace capstep::control
