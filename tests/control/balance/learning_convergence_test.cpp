// The learner on a LIP walker with a deliberate model error: the controller believes a wrong CoM
// height (and the feet land off the commanded spot), so the model's step misses the apex; online
// learning must remove most of that error.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/balance/capture_step_controller.hpp"
#include "control/balance/step_learner.hpp"
#include "tests/control/balance/lip_plant.hpp"

namespace capstep::control {
namespace {

CaptureStepParams controller_params(double omega) {
  CaptureStepParams p;
  p.omega = omega;
  p.alpha = 0.04;
  p.delta = 0.055;
  p.nominal_step_size = 0.11;
  p.min_step_size = 0.05;
  p.max_step_size = 0.40;
  p.max_step_time = 2.0;
  return p;
}

struct Walk {
  std::vector<double> apex;       // mirrored apex distance of every step (NaN: no apex)
  std::vector<double> push_apex;  // apex of each capture step (first step after a push)
  bool crossed = false;
};

// Runs `steps` steps at 1 kHz. Every `push_every` steps (0: never), an outward push `push` is
// applied 0.05 s into the step.
Walk walk(const CaptureStepParams& p, BalanceMode mode, test::LipPlant& plant, StepLearner* learner,
          int steps, int push_every = 0, double push = 0.0) {
  Walk out;
  const double dt = 1e-3;
  double t_in_step = 0.0;
  int step = 0;
  bool push_pending = false;
  bool pushed_this_step = false;
  while (step < steps) {
    if (push_every > 0 && step % push_every == push_every - 1 && !pushed_this_step &&
        t_in_step >= 0.05) {
      plant.s.ydot += plant.support_sign * push;
      pushed_this_step = true;
      push_pending = true;
    }
    const int l = plant.support_sign;
    const double ym = l * plant.s.y, ydm = l * plant.s.ydot;
    double f = 0.0;
    if (learner) {
      learner->record(ym, ydm);
      f = learner->correction(ym, ydm);
    }
    const StepCommand c = compute_capture_step(p, mode, {plant.s.y, plant.s.ydot, l, t_in_step, f});
    if (c.status == CaptureStepCase::crossing) {
      out.crossed = true;
      return out;
    }
    if (c.T < dt) {
      plant.propagate(c.T);
      plant.exchange(c.step_size);
      if (learner) learner->support_exchanged();
      ++step;
      t_in_step = 0.0;
      pushed_this_step = false;
      const double a = plant.support_sign * lip_apex_location(plant.s, plant.omega);
      out.apex.push_back(a);
      if (push_pending) out.push_apex.push_back(a);
      push_pending = false;
    } else {
      plant.propagate(dt);
      t_in_step += dt;
    }
  }
  return out;
}

double mean_abs_error(const std::vector<double>& v, std::size_t from, std::size_t to,
                      double alpha) {
  double s = 0.0;
  for (std::size_t i = from; i < to; ++i) s += std::abs(v[i] - alpha);
  return s / static_cast<double>(to - from);
}

constexpr double kOmegaPlant = 4.0;         // h = 0.613 m
const double kOmegaWrong = lip_omega(0.5);  // the controller believes h = 0.5 m

TEST(LearningConvergence, SteadyWalkingWithWrongComHeight) {
  const CaptureStepParams p = controller_params(kOmegaWrong);
  test::LipPlant model_only{kOmegaPlant, 0.0, {p.delta, -0.12}, 1};
  const Walk base = walk(p, BalanceMode::timing_step, model_only, nullptr, 60);
  ASSERT_FALSE(base.crossed);
  const double e0 = mean_abs_error(base.apex, 50, 60, p.alpha);
  EXPECT_GT(e0, 0.003) << "the model error must be visible without learning";

  StepLearner learner(StepLearnerParams{}, p.alpha);
  test::LipPlant plant{kOmegaPlant, 0.0, {p.delta, -0.12}, 1};
  const Walk learned = walk(p, BalanceMode::timing_step_learning, plant, &learner, 60);
  ASSERT_FALSE(learned.crossed);
  const double e1 = mean_abs_error(learned.apex, 50, 60, p.alpha);
  EXPECT_LE(e1, 0.2 * e0) << "e0 " << e0 << " e1 " << e1;
  // Bounded number of steps: within 30 steps the error is already down by 80 %.
  EXPECT_LE(mean_abs_error(learned.apex, 25, 30, p.alpha), 0.2 * e0);
}

TEST(LearningConvergence, RepeatedPushesWithWrongHeightAndFootOffset) {
  const CaptureStepParams p = controller_params(kOmegaWrong);
  const int steps = 8 * 40;  // 40 pushes, one every 8 steps
  test::LipPlant model_only{kOmegaPlant, 0.008, {p.delta, -0.12}, 1};
  const Walk base = walk(p, BalanceMode::timing_step, model_only, nullptr, steps, 8, 0.3);
  ASSERT_FALSE(base.crossed);
  ASSERT_EQ(base.push_apex.size(), 40u);
  const double e0 = mean_abs_error(base.push_apex, 30, 40, p.alpha);
  EXPECT_GT(e0, 0.005);

  StepLearner learner(StepLearnerParams{}, p.alpha);
  test::LipPlant plant{kOmegaPlant, 0.008, {p.delta, -0.12}, 1};
  const Walk learned = walk(p, BalanceMode::timing_step_learning, plant, &learner, steps, 8, 0.3);
  ASSERT_FALSE(learned.crossed);
  ASSERT_EQ(learned.push_apex.size(), 40u);
  const double e1 = mean_abs_error(learned.push_apex, 30, 40, p.alpha);
  EXPECT_LE(e1, 0.2 * e0) << "capture-step apex error, model only " << e0 << ", learned " << e1;
  EXPECT_GT(learner.stats().updates, 200u);
}

// Starting on the other foot with the mirrored state learns the very same table: one table serves
// both legs.
TEST(LearningConvergence, LearnerIsMirrorSymmetric) {
  const CaptureStepParams p = controller_params(kOmegaWrong);
  StepLearner right(StepLearnerParams{}, p.alpha), left(StepLearnerParams{}, p.alpha);
  test::LipPlant a{kOmegaPlant, 0.005, {p.delta, -0.12}, 1};
  test::LipPlant b{kOmegaPlant, 0.005, {-p.delta, 0.12}, -1};
  const Walk wa = walk(p, BalanceMode::timing_step_learning, a, &right, 40, 5, 0.25);
  const Walk wb = walk(p, BalanceMode::timing_step_learning, b, &left, 40, 5, 0.25);
  EXPECT_EQ(wa.apex, wb.apex);
  EXPECT_EQ(right.values(), left.values());
  EXPECT_GT(right.stats().updates, 30u);
}

}  // namespace
}  // namespace capstep::control
