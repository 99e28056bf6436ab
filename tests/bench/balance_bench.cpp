// Per-cycle cost of the balance stage: capture-step controller + learner + stepping gait + leg IK.
// Target: <= 1 us median for BM_BalanceStageCycle. The CoM follows an ideal LIP walker with a
// 5 % model error and periodic pushes, so the controller branches, the learner updates and the
// gait exchanges support as they do on the robot.
// Run: build/tests/bench/balance_bench --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "control/balance/balance_stage.hpp"
#include "control/gait/model_leg_ik.hpp"
#include "control/gait/simple_leg_ik.hpp"
#include "control/model/robot_model.hpp"
#include "control/model/robot_state.hpp"

namespace {

using namespace capstep::control;

const RobotModel& model() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

BalanceConfig config() {
  return load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
}

// Recorded CoM samples (support frame, per 1 ms cycle) of a LIP walk under the stage itself.
struct Sample {
  double y, ydot;
};
std::vector<Sample> record_walk(const BalanceConfig& c, int cycles) {
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  BalanceConfig cc = c;
  cc.startup_open_loop_steps = 0;
  BalanceStage stage(cc, ik, {{{0, 1, 2, 3, 4, 5}, {6, 7, 8, 9, 10, 11}}});
  const CaptureStepParams& p = c.controller;
  const double omega = p.omega * 0.95;
  LipState s{p.delta, -omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha)};
  std::array<double, 12> q{};
  std::vector<Sample> out;
  stage.reset(0.0, 1);
  for (int i = 0; i < cycles; ++i) {
    if (i % 2000 == 1000) s.ydot += stage.support_sign() * 0.25;  // push outward
    out.push_back({s.y, s.ydot});
    const BalanceOutput& o = stage.update({i * 1e-3, s.y, s.ydot}, q.data(), q.size());
    s = lip_propagate(s, omega, 1e-3);
    if (o.exchanged) s.y -= o.command.step_size;
  }
  return out;
}

// The robot's configuration: the model's analytic leg IK, targets written into a JointVector.
void BM_BalanceStageCycle(benchmark::State& state) {
  const BalanceConfig c = config();
  const std::vector<Sample> walk = record_walk(c, 20000);
  const ModelLegIk ik(model());
  BalanceConfig cc = c;
  cc.startup_open_loop_steps = 0;
  BalanceStage stage(cc, ik, ik.leg_joints());
  JointVector q = standing_pose(model());
  std::size_t i = 0;
  double t = 0.0;
  for (auto _ : state) {
    const Sample& s = walk[i];
    t += 1e-3;
    const BalanceOutput& o =
        stage.update({t, s.y, s.ydot}, q.data(), static_cast<std::size_t>(q.size()));
    benchmark::DoNotOptimize(o.command.T);
    benchmark::DoNotOptimize(q.data());
    if (++i == walk.size()) {
      i = 0;
      stage.reset(t, 1);
    }
  }
  state.counters["steps"] = static_cast<double>(stage.output().steps);
}
BENCHMARK(BM_BalanceStageCycle);

void BM_CaptureStepController(benchmark::State& state) {
  const BalanceConfig c = config();
  const std::vector<Sample> walk = record_walk(c, 4000);
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = walk[i];
    const StepCommand cmd = compute_capture_step(c.controller, BalanceMode::timing_step_learning,
                                                 {s.y, s.ydot, s.y >= 0 ? 1 : -1, 0.1, 0.001});
    benchmark::DoNotOptimize(cmd);
    if (++i == walk.size()) i = 0;
  }
}
BENCHMARK(BM_CaptureStepController);

void BM_LearnerRecordAndCorrection(benchmark::State& state) {
  const BalanceConfig c = config();
  StepLearner learner(c.learner, c.controller.alpha);
  const std::vector<Sample> walk = record_walk(c, 4000);
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = walk[i];
    const double l = s.y >= 0 ? 1.0 : -1.0;
    learner.record(l * s.y, l * s.ydot);
    benchmark::DoNotOptimize(learner.correction(l * s.y, l * s.ydot));
    if (++i % 430 == 0) learner.support_exchanged();
    if (i == walk.size()) i = 0;
  }
}
BENCHMARK(BM_LearnerRecordAndCorrection);

void BM_SteppingGait(benchmark::State& state) {
  SteppingGait gait(config().gait);
  for (auto _ : state) {
    const bool ex =
        gait.update(1e-3, {0.43 - gait.time_in_step(), gait.support_sign() * 0.16}, std::nan(""));
    benchmark::DoNotOptimize(ex);
    benchmark::DoNotOptimize(gait.foot(GaitLeg::left));
  }
}
BENCHMARK(BM_SteppingGait);

void BM_SimpleLegIkBothLegs(benchmark::State& state) {
  const SimpleLegIk ik(0.28, 0.28, 0.045);
  FootTarget l, r;
  l.p_hip_sole = {0.0, 0.01, -0.55};
  r.p_hip_sole = {0.0, -0.02, -0.57};
  LegAngles ql{}, qr{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ik.solve(GaitLeg::left, l, ql));
    benchmark::DoNotOptimize(ik.solve(GaitLeg::right, r, qr));
    l.p_hip_sole[2] += 1e-9;  // keep the inputs changing
  }
}
BENCHMARK(BM_SimpleLegIkBothLegs);

void BM_ModelLegIkBothLegs(benchmark::State& state) {
  const ModelLegIk ik(model());
  FootTarget l, r;
  l.p_hip_sole = {0.0, 0.01, -0.55};
  r.p_hip_sole = {0.0, -0.02, -0.57};
  LegAngles ql{}, qr{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ik.solve(GaitLeg::left, l, ql));
    benchmark::DoNotOptimize(ik.solve(GaitLeg::right, r, qr));
    l.p_hip_sole[2] += 1e-9;
  }
}
BENCHMARK(BM_ModelLegIkBothLegs);

}  // namespace

BENCHMARK_MAIN();
