// The estimation + kinematics stage of one cycle: Mahony attitude update, then forward kinematics
// with velocities, CoM and CoM velocity, support foot and CoM in the support frame.
//
// Run: build/tests/bench/estimation_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "control/estimation/attitude_estimator.hpp"
#include "control/kinematics/support_frame.hpp"

namespace {

using namespace capstep::control;

const RobotModel& model() {
  static const RobotModel m = RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                               std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

capstep::ImuSample sample() {
  capstep::ImuSample s;
  s.valid = true;
  s.stale = false;
  s.acc_in_imu_m_s2 = {0.3, -0.2, 9.7};
  s.gyro_in_imu_rad_s = {0.01, 0.02, -0.01};
  s.mag_in_imu = {0.25, 0.01, -0.43};
  return s;
}

void BM_attitude_update(benchmark::State& st) {
  const AttitudeEstimatorModel em = make_attitude_estimator_model(model());
  AttitudeEstimatorData d;
  capstep::ImuSample s = sample();
  for (auto _ : st) {
    s.gyro_in_imu_rad_s[0] += 1e-9;
    update_attitude(em, d, s, 0.001);
    benchmark::DoNotOptimize(d.R_world_trunk);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_attitude_update);

void BM_proprioception(benchmark::State& st) {
  const RobotModel& m = model();
  KinematicsData kin(m);
  SupportFrameData sf;
  RobotState state(m);
  state.q = standing_pose(m);
  state.dq.setConstant(0.1);
  for (auto _ : st) {
    state.q[0] += 1e-9;
    update_proprioception(m, state, 0.001, kin, sf);
    benchmark::DoNotOptimize(sf.com_in_support);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_proprioception);

void BM_estimation_kinematics_stage(benchmark::State& st) {
  const RobotModel& m = model();
  const AttitudeEstimatorModel em = make_attitude_estimator_model(m);
  AttitudeEstimatorData est;
  KinematicsData kin(m);
  SupportFrameData sf;
  RobotState state(m);
  state.q = standing_pose(m);
  state.dq.setConstant(0.1);
  capstep::ImuSample s = sample();
  for (auto _ : st) {
    s.gyro_in_imu_rad_s[0] += 1e-9;
    update_attitude(em, est, s, 0.001);
    state.R_world_trunk = est.R_world_trunk;
    state.omega_trunk_in_trunk = est.omega_trunk_in_trunk;
    update_proprioception(m, state, 0.001, kin, sf);
    benchmark::DoNotOptimize(sf.com_vel_in_support);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_estimation_kinematics_stage);

}  // namespace

BENCHMARK_MAIN();
