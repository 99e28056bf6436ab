// Compliant actuation on the shipped URDF: gravity torques with the weight on the soles, the
// fixed-trunk RNEA of the free subtrees, and the whole stage (gravity + roles + substitution), each
// after a forward-kinematics pass done outside the timed region (as in the loop, where the
// kinematics stage has already run). Configurations vary every iteration (256 random ones).
//
// Run: build/tests/bench/actuation_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "control/actuation/actuation_stage.hpp"

namespace {

using namespace capstep::control;

const RobotModel& model() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

// 256 forward-kinematics results of random configurations within the joint limits.
const std::vector<KinematicsData>& poses() {
  static const std::vector<KinematicsData> all = [] {
    const RobotModel& m = model();
    std::vector<KinematicsData> v;
    std::mt19937_64 rng(1);
    for (int i = 0; i < 256; ++i) {
      JointVector q(static_cast<Eigen::Index>(m.dof()));
      for (std::size_t j = 0; j < m.dof(); ++j) {
        q[static_cast<Eigen::Index>(j)] =
            std::uniform_real_distribution<double>(m.joint(j).lower_rad, m.joint(j).upper_rad)(rng);
      }
      v.emplace_back(m);
      forward_kinematics(m, v.back(), q);
    }
    return v;
  }();
  return all;
}

void BM_gravity_torque(benchmark::State& state) {
  const FeedForwardModel ff(model());
  FeedForwardData d;
  const auto& kin = poses();
  std::size_t i = 0;
  for (auto _ : state) {
    gravity_torque(ff, kin[i++ & 255], Eigen::Vector3d(0.1, -0.2, -9.8), 0.3, d);
    benchmark::DoNotOptimize(d.tau_gravity_nm.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_gravity_torque);

void BM_inertial_torque(benchmark::State& state) {
  const FeedForwardModel ff(model());
  FeedForwardData d;
  const auto& kin = poses();
  std::vector<double> dq(model().dof(), 0.5), qdd(model().dof(), 5.0);
  std::size_t i = 0;
  for (auto _ : state) {
    inertial_torque(ff, kin[i++ & 255], dq.data(), qdd.data(), 0.0, d);
    benchmark::DoNotOptimize(d.tau_inertial_nm.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_inertial_torque);

void BM_actuation_stage(benchmark::State& state) {
  const ActuationConfig c =
      load_actuation_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/actuation.yaml", model());
  ActuationStage stage(model(), c);
  const auto& kin = poses();
  const JointVector q_ref = standing_pose(model());
  capstep::ActuatorCommand cmd;
  std::size_t i = 0;
  for (auto _ : state) {
    stage.update(kin[i & 255], Eigen::Vector3d(0.1, -0.2, -9.8), (i % 11) / 10.0, q_ref.data(),
                 cmd);
    ++i;
    benchmark::DoNotOptimize(cmd.q_goal_rad.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_actuation_stage);

}  // namespace

BENCHMARK_MAIN();
