// The whole balance cycle (controller + learner + gait + IK) closed around an ideal LIP walker
// whose foot lands where the gait put it.
#include "control/balance/balance_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/gait/simple_leg_ik.hpp"
#include "tests/control/balance/allocation_probe.hpp"
#include "tests/control/balance/lip_plant.hpp"

namespace capstep::control {
namespace {

constexpr std::array<std::array<int, 6>, 2> kLegJoints{{{0, 1, 2, 3, 4, 5}, {6, 7, 8, 9, 10, 11}}};

BalanceConfig config(BalanceMode mode) {
  BalanceConfig c = load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  c.mode = mode;
  c.startup_open_loop_steps = 0;  // the LIP plant has no sway dynamics: start on the orbit
  // Fixed LIP parameters, so `capstep identify` rewriting the config cannot change these tests.
  c.controller.omega = 3.69;
  c.controller.alpha = 0.06;
  c.controller.delta = 0.08;
  c.controller.nominal_step_size = 0.16;
  c.controller.min_step_size = 0.13;
  c.controller.max_step_size = 0.35;
  return c;
}

// A LIP walker on the controller's nominal orbit: at delta, moving inward, right support.
test::LipPlant nominal_plant(const CaptureStepParams& p) {
  const double v = p.omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha);
  return test::LipPlant{p.omega, 0.0, {p.delta, -v}, 1};
}

// The sagittal foot placement on, with a given pull back to the spot.
BalanceConfig sagittal_config(double position_gain) {
  BalanceConfig c = config(BalanceMode::timing_step);
  c.gait.sagittal_gain = 0.5;
  c.gait.sagittal_max_step = 0.06;
  c.gait.sagittal_position_gain = position_gain;
  return c;
}

struct Trace {
  std::vector<double> apex;        // mirrored apex after every exchange
  std::vector<double> step_times;  // duration of every step
  std::vector<double> push_apex;   // apex after the exchange following a push
  int crossings = 0;
};

Trace run(BalanceStage& stage, test::LipPlant& plant, double seconds, int push_every = 0,
          double push = 0.0) {
  const double dt = 0.001;
  std::array<double, 20> q{};
  Trace r;
  double t = 0.0, t_step = 0.0;
  std::uint64_t last_push_step = 0;
  bool pending = false;
  stage.reset(0.0, plant.support_sign);
  for (int i = 0; t < seconds; ++i) {
    const auto steps = stage.output().steps;
    if (push_every > 0 && steps > 0 && steps % push_every == 0 && steps != last_push_step &&
        stage.gait().time_in_step() > 0.05) {
      plant.s.ydot += plant.support_sign * push;
      last_push_step = steps;
      pending = true;
    }
    EXPECT_EQ(stage.support_sign(), plant.support_sign);
    const BalanceOutput& out = stage.update({t, plant.s.y, plant.s.ydot}, q.data(), q.size());
    if (out.command.status == CaptureStepCase::crossing) ++r.crossings;
    plant.propagate(dt);
    t += dt;
    if (out.exchanged) {
      plant.exchange(out.command.step_size);
      const double a = plant.support_sign * lip_apex_location(plant.s, plant.omega);
      r.apex.push_back(a);
      r.step_times.push_back(t - t_step);
      t_step = t;
      if (pending) r.push_apex.push_back(a);
      pending = false;
    }
  }
  return r;
}

// A gait the legs cannot reach (a leg height from another robot) is refused at configure time,
// naming the key, instead of running with every foot target clamped.
TEST(BalanceStage, RefusesAGaitTheLegsCannotReach) {
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceConfig c = config(BalanceMode::open_loop);
  c.gait.leg_height = 5.0;
  try {
    BalanceStage stage(c, ik, kLegJoints);
    FAIL() << "accepted gait.leg_height = 5 m";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gait.leg_height = 5 m"), std::string::npos) << e.what();
  }
  c.gait.leg_height = 0.5;
  EXPECT_NO_THROW(BalanceStage(c, ik, kLegJoints));
}

TEST(BalanceStage, WalksTheNominalOrbitOnAnIdealPlant) {
  const BalanceConfig c = config(BalanceMode::timing_step);
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage stage(c, ik, kLegJoints);
  const CaptureStepParams& p = c.controller;
  test::LipPlant plant = nominal_plant(p);
  const Trace r = run(stage, plant, 5.0);
  ASSERT_GT(r.apex.size(), 8u);
  for (std::size_t i = 0; i < r.apex.size(); ++i) {
    EXPECT_NEAR(r.apex[i], p.alpha, 0.001) << i;
    // The exchange lands on the 1 ms cycle after the predicted instant; the CoM is then up to
    // 0.2 mm past delta, which moves the next apex by a fraction of a mm and the step time by a few
    // ms (d(2 tau)/d(apex) is ~10 s/m here).
    EXPECT_NEAR(r.step_times[i], 2 * nominal_half_step_time(p), 0.008) << i;
  }
  EXPECT_EQ(r.crossings, 0);
  EXPECT_TRUE(stage.output().ik_ok);
}

TEST(BalanceStage, CaptureStepAbsorbsPushesThatDefeatTimingAlone) {
  const CaptureStepParams p = config(BalanceMode::timing_step).controller;
  const double v = p.omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha);
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage step(config(BalanceMode::timing_step), ik, kLegJoints);
  test::LipPlant a{p.omega, 0.0, {p.delta, -v}, 1};
  const Trace rs = run(step, a, 12.0, 6, 0.35);
  ASSERT_GE(rs.push_apex.size(), 3u);
  for (const double apex : rs.push_apex) EXPECT_NEAR(apex, p.alpha, 0.003);
  EXPECT_EQ(rs.crossings, 0);

  BalanceStage timing(config(BalanceMode::timing), ik, kLegJoints);
  test::LipPlant b{p.omega, 0.0, {p.delta, -v}, 1};
  const Trace rt = run(timing, b, 12.0, 6, 0.35);
  EXPECT_GT(rt.crossings, 0) << "the nominal step after a 0.35 m/s push lets the CoM cross";
}

TEST(BalanceStage, LearnsAWrongComHeightThroughTheWholeCycle) {
  BalanceConfig c = config(BalanceMode::timing_step);
  const CaptureStepParams& p = c.controller;
  const double omega_plant = p.omega * 0.9;  // the true CoM is 23 % higher than the model's
  const double v = omega_plant * std::sqrt(p.delta * p.delta - p.alpha * p.alpha);
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage model_only(c, ik, kLegJoints);
  test::LipPlant a{omega_plant, 0.0, {p.delta, -v}, 1};
  const Trace r0 = run(model_only, a, 30.0, 5, 0.25);
  c.mode = BalanceMode::timing_step_learning;
  BalanceStage learning(c, ik, kLegJoints);
  test::LipPlant b{omega_plant, 0.0, {p.delta, -v}, 1};
  const Trace r1 = run(learning, b, 30.0, 5, 0.25);
  ASSERT_GE(r0.push_apex.size(), 10u);
  ASSERT_GE(r1.push_apex.size(), 10u);
  auto late_error = [&](const std::vector<double>& v2) {
    double s = 0;
    for (std::size_t i = v2.size() - 5; i < v2.size(); ++i) s += std::abs(v2[i] - p.alpha);
    return s / 5;
  };
  const double e0 = late_error(r0.push_apex), e1 = late_error(r1.push_apex);
  EXPECT_GT(e0, 0.003);
  EXPECT_LE(e1, 0.2 * e0) << "model only " << e0 << ", learned " << e1;
  EXPECT_GT(learning.learner().stats().updates, 20u);
  EXPECT_EQ(model_only.learner().stats().updates, 0u) << "only the learning mode learns";
}

TEST(BalanceStage, WritesLegTargetsAtTheModelIndices) {
  const BalanceConfig c = config(BalanceMode::timing_step);
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage stage(c, ik, {{{10, 11, 12, 13, 14, 15}, {2, 3, 4, 5, 6, 7}}});
  std::array<double, 20> q;
  q.fill(99.0);
  stage.reset(0.0, 1);
  stage.update({0.001, c.controller.delta, -0.1}, q.data(), q.size());
  LegAngles left{}, right{};
  ik.solve(GaitLeg::left, stage.gait().foot(GaitLeg::left), left);
  ik.solve(GaitLeg::right, stage.gait().foot(GaitLeg::right), right);
  for (int k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(q[10 + k], left[k]);
    EXPECT_DOUBLE_EQ(q[2 + k], right[k]);
  }
  EXPECT_EQ(q[0], 99.0);
  EXPECT_EQ(q[19], 99.0);
  EXPECT_GT(q[13], 0.1) << "bent knee";
}

// Sagittal placement: a CoM drifting forward (or back) makes the swing foot land ahead of (or
// behind) the support foot by sagittal_gain times the LIP capture point x + xdot / omega.
TEST(BalanceStage, SwingFootLandsOnTheScaledSagittalCapturePoint) {
  for (const double xdot : {0.1, -0.1}) {
    const BalanceConfig c = sagittal_config(0.0);  // the pull back to the spot: next test
    const SimpleLegIk ik(0.28, 0.28, 0.045);
    BalanceStage stage(c, ik, kLegJoints);
    test::LipPlant plant = nominal_plant(c.controller);
    std::array<double, 20> q{};
    stage.reset(0.0, plant.support_sign);
    const double x = 0.01 * (xdot > 0 ? 1 : -1);
    const double want = 0.5 * (x + xdot / c.controller.omega);
    double t = 0.0;
    int exchanges = 0;
    for (int i = 0; i < 3000 && exchanges < 2; ++i) {
      const GaitLeg swing =
          stage.gait().support_leg() == GaitLeg::left ? GaitLeg::right : GaitLeg::left;
      const double dx = stage.gait().foot(swing).p_hip_sole[0] -
                        stage.gait().foot(stage.gait().support_leg()).p_hip_sole[0];
      BalanceInput in{t, plant.s.y, plant.s.ydot};
      in.com_x_in_support = x;
      in.com_xdot_in_support = xdot;
      const BalanceOutput& out = stage.update(in, q.data(), q.size());
      plant.propagate(0.001);
      t += 0.001;
      if (out.exchanged) {
        plant.exchange(out.command.step_size);
        EXPECT_NEAR(dx, want, 1e-3) << "xdot " << xdot << " step " << exchanges;
        ++exchanges;
      }
    }
    EXPECT_EQ(exchanges, 2);
  }
}

// The pull back to the spot: a CoM 5 cm ahead at the start makes the first step go forward; then,
// with the CoM at rest over the support foot, the odometry walks the feet back to the spot.
TEST(BalanceStage, SagittalStepPullsBackToTheSpot) {
  const BalanceConfig c = sagittal_config(0.2);
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage stage(c, ik, kLegJoints);
  test::LipPlant plant = nominal_plant(c.controller);
  std::array<double, 20> q{};
  stage.reset(0.0, plant.support_sign);
  double t = 0.0;
  std::vector<double> odometry;
  for (int i = 0; i < 6000 && odometry.size() < 8; ++i) {
    BalanceInput in{t, plant.s.y, plant.s.ydot};
    // A CoM pushed 5 cm ahead at the start, then at rest over the support foot, as if the feet
    // had walked under it: the pull back must walk the feet (and CoM) back towards the spot.
    in.com_x_in_support = odometry.empty() ? 0.05 : 0.0;
    const BalanceOutput& out = stage.update(in, q.data(), q.size());
    plant.propagate(0.001);
    t += 0.001;
    if (out.exchanged) {
      plant.exchange(out.command.step_size);
      odometry.push_back(stage.gait().sagittal_odometry());
    }
  }
  ASSERT_EQ(odometry.size(), 8u);
  EXPECT_GT(odometry[0], 0.01) << "the first step goes towards the CoM";
  EXPECT_LT(std::abs(odometry.back()), 0.5 * odometry[0]) << "and the next ones walk back";
}

// The learner's disturbance test: on an ideal LIP (constant orbital energy within a step) no
// step is taken as disturbed; every 0.5 m/s push is. (The energy test is blind to a push that
// turns ydot into about -ydot: E depends on ydot^2. The pushes here hit the inward-moving CoM
// outward, -0.2 -> +0.3 m/s, which raises E by 0.025 J/kg.)
TEST(BalanceStage, PushesAreDetectedAsDisturbancesUndisturbedStepsAreNot) {
  BalanceConfig c = config(BalanceMode::timing_step_learning);
  c.learner.disturbance_energy = 0.025;
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  {
    BalanceStage stage(c, ik, kLegJoints);
    test::LipPlant plant = nominal_plant(c.controller);
    run(stage, plant, 5.0);
    EXPECT_EQ(stage.learner().stats().disturbances, 0u);
    EXPECT_GT(stage.learner().stats().updates, 8u);
  }
  {
    BalanceStage stage(c, ik, kLegJoints);
    test::LipPlant plant = nominal_plant(c.controller);
    const Trace r = run(stage, plant, 10.0, 4, 0.5);
    ASSERT_GT(r.push_apex.size(), 3u);
    EXPECT_EQ(stage.learner().stats().disturbances, r.push_apex.size());
  }
}

TEST(BalanceStage, StartupStepsRunOpenLoop) {
  BalanceConfig c = config(BalanceMode::timing_step_learning);
  c.startup_open_loop_steps = 2;
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage stage(c, ik, kLegJoints);
  std::array<double, 12> q{};
  stage.reset(0.0, 1);
  int sign = 1;
  double t = 0.0;
  BalanceMode first = BalanceMode::timing, last = BalanceMode::open_loop;
  bool started = false;
  while (stage.output().steps < 3) {
    t += 0.001;
    const BalanceOutput& o = stage.update({t, sign * c.controller.delta, 0.0}, q.data(), q.size());
    if (!started) first = o.mode_used;
    started = true;
    last = o.mode_used;
    sign = o.support_sign;
  }
  EXPECT_EQ(first, BalanceMode::open_loop);
  EXPECT_EQ(last, BalanceMode::timing_step_learning);
  // Start-up steps are not learned from: had they been recorded, the apexes of steps 2 and 3
  // would have updated them.
  EXPECT_EQ(stage.learner().stats().updates, 0u);
  EXPECT_NEAR(t, 2 * c.controller.open_loop_step_time, 0.3);
}

TEST(BalanceStage, UpdateIsAllocationFree) {
  const BalanceConfig c = config(BalanceMode::timing_step_learning);
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceStage stage(c, ik, kLegJoints);
  const CaptureStepParams& p = c.controller;
  const double v = p.omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha);
  test::LipPlant plant{p.omega * 0.95, 0.0, {p.delta, -v}, 1};
  std::array<double, 12> q{};
  stage.reset(0.0, 1);
  capstep::test::AllocationScope scope;
  double t = 0.0;
  for (int i = 0; i < 5000; ++i) {
    t += 0.001;
    const BalanceOutput& o = stage.update({t, plant.s.y, plant.s.ydot}, q.data(), q.size());
    plant.propagate(0.001);
    if (o.exchanged) plant.exchange(o.command.step_size);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(stage.output().steps, 5u);
  EXPECT_GT(stage.learner().stats().updates, 3u);
}

static_assert(noexcept(std::declval<BalanceStage&>().update(BalanceInput{}, nullptr, 0)));

}  // namespace
}  // namespace capstep::control
