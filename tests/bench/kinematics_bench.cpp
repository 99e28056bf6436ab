// Whole-body forward kinematics + CoM (+ CoM velocity) on the shipped URDF: capstep side by side
// with orocos-kdl doing the same work in its fastest way
// (tests/control/kinematics/kdl_reference.hpp: one pass over the KDL tree's segments in a
// precomputed parent-first order with Segment::pose and KDL::Frame products,
// FrameVel/Segment::twist for velocities -- no solver call per link, no map lookups). Plus the
// batched sincos against libm, and the leg IK: the analytic solver and the numerical one
// (damped least squares, warm-started) on the same gait-like foot trajectory, and the numerical one
// on the second robot (tests/models), whose legs the analytic solver cannot do.
//
// Run: build/tests/bench/kinematics_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "control/kinematics/forward_kinematics.hpp"
#include "control/kinematics/leg_ik.hpp"
#include "control/kinematics/leg_ik_numeric.hpp"
#include "tests/models/kidsize_paths.hpp"
#include "control/kinematics/sincos.hpp"
#include "tests/control/kinematics/kdl_reference.hpp"

namespace {

using namespace capstep::control;

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";

const RobotModel& model() {
  static const RobotModel m = RobotModel::load(kUrdf, kConfig);
  return m;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

JointVector random_q(std::uint64_t seed) {
  const RobotModel& m = model();
  std::mt19937_64 rng(seed);
  JointVector q(static_cast<Eigen::Index>(m.dof()));
  for (std::size_t j = 0; j < m.dof(); ++j) {
    q[static_cast<Eigen::Index>(j)] =
        std::uniform_real_distribution<double>(m.joint(j).lower_rad, m.joint(j).upper_rad)(rng);
  }
  return q;
}

void BM_fk_com_capstep(benchmark::State& st) {
  const RobotModel& m = model();
  KinematicsData d(m);
  JointVector q = random_q(1);
  for (auto _ : st) {
    q[0] += 1e-9;  // fresh input every iteration
    forward_kinematics(m, d, q);
    benchmark::DoNotOptimize(center_of_mass(m, d));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_capstep);

void BM_fk_com_kdl(benchmark::State& st) {
  test::KdlReference kdl(slurp(kUrdf), model());
  JointVector q = random_q(1);
  for (auto _ : st) {
    q[0] += 1e-9;
    benchmark::DoNotOptimize(kdl.fk_com(q.data()));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_kdl);

// The textbook KDL recursion over the tree (children pointers, q_nr), for reference. Its joint
// vector is kept in KDL's order, so no reordering is timed.
void BM_fk_com_kdl_tree_recursive(benchmark::State& st) {
  test::KdlReference kdl(slurp(kUrdf), model());
  const JointVector q = random_q(1);
  KDL::JntArray q_kdl(kdl.tree.getNrOfJoints());
  kdl.to_kdl_order(q.data(), q_kdl);
  const unsigned first = kdl.kdl_q_nr[0];
  for (auto _ : st) {
    q_kdl(first) += 1e-9;
    benchmark::DoNotOptimize(kdl.fk_com_tree_recursive(q_kdl));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_kdl_tree_recursive);

void BM_fk_com_vel_capstep(benchmark::State& st) {
  const RobotModel& m = model();
  KinematicsData d(m);
  JointVector q = random_q(1), dq = random_q(2);
  for (auto _ : st) {
    q[0] += 1e-9;
    forward_kinematics(m, d, q, dq);
    benchmark::DoNotOptimize(center_of_mass_velocity(m, d));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_vel_capstep);

void BM_fk_com_vel_kdl(benchmark::State& st) {
  test::KdlReference kdl(slurp(kUrdf), model());
  JointVector q = random_q(1), dq = random_q(2);
  KDL::Vector com, vel;
  for (auto _ : st) {
    q[0] += 1e-9;
    kdl.fk_com_vel(q.data(), dq.data(), com, vel);
    benchmark::DoNotOptimize(com);
    benchmark::DoNotOptimize(vel);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_vel_kdl);

// Every joint changes every iteration, as on the robot: both sides walk through the same 256
// random configurations. (In the benchmarks above only q[0] changes; KDL's Joint::pose keeps the
// rotation of the last angle it saw and skips sin/cos and Rot2 when the angle repeats, which
// favours KDL there.)
const std::vector<std::pair<JointVector, JointVector>>& configurations() {
  static const auto c = [] {
    std::vector<std::pair<JointVector, JointVector>> v;
    for (std::uint64_t i = 0; i < 256; ++i) v.emplace_back(random_q(100 + i), random_q(1000 + i));
    return v;
  }();
  return c;
}

void BM_fk_com_capstep_varying(benchmark::State& st) {
  const RobotModel& m = model();
  KinematicsData d(m);
  const auto& c = configurations();
  std::size_t i = 0;
  for (auto _ : st) {
    forward_kinematics(m, d, c[i++ & 255u].first);
    benchmark::DoNotOptimize(center_of_mass(m, d));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_capstep_varying);

void BM_fk_com_kdl_varying(benchmark::State& st) {
  test::KdlReference kdl(slurp(kUrdf), model());
  const auto& c = configurations();
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(kdl.fk_com(c[i++ & 255u].first.data()));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_kdl_varying);

void BM_fk_com_vel_capstep_varying(benchmark::State& st) {
  const RobotModel& m = model();
  KinematicsData d(m);
  const auto& c = configurations();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& [q, dq] = c[i++ & 255u];
    forward_kinematics(m, d, q, dq);
    benchmark::DoNotOptimize(center_of_mass_velocity(m, d));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_vel_capstep_varying);

void BM_fk_com_vel_kdl_varying(benchmark::State& st) {
  test::KdlReference kdl(slurp(kUrdf), model());
  const auto& c = configurations();
  std::size_t i = 0;
  KDL::Vector com, vel;
  for (auto _ : st) {
    const auto& [q, dq] = c[i++ & 255u];
    kdl.fk_com_vel(q.data(), dq.data(), com, vel);
    benchmark::DoNotOptimize(com);
    benchmark::DoNotOptimize(vel);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_fk_com_vel_kdl_varying);

void BM_sincos_batch_20(benchmark::State& st) {
  JointVector q = random_q(1);
  alignas(64) std::array<double, kMaxDof> s{}, c{};
  for (auto _ : st) {
    q[0] += 1e-9;
    sincos_batch(q.data(), s.data(), c.data(), model().dof());
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_sincos_batch_20);

void BM_libm_sincos_20(benchmark::State& st) {
  JointVector q = random_q(1);
  std::array<double, kMaxDof> s{}, c{};
  for (auto _ : st) {
    q[0] += 1e-9;
    for (std::size_t i = 0; i < model().dof(); ++i) {
      s[i] = std::sin(q[static_cast<Eigen::Index>(i)]);
      c[i] = std::cos(q[static_cast<Eigen::Index>(i)]);
    }
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_libm_sincos_20);

void BM_leg_ik(benchmark::State& st) {
  const LegIkModel leg = make_leg_ik_model(model(), Foot::left);
  Transform X;
  X.p = Eigen::Vector3d(0.03, 0.01, -0.52);
  X.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
  std::array<double, 6> a{};
  for (auto _ : st) {
    X.p.x() += 1e-9;
    benchmark::DoNotOptimize(leg_ik(leg, X, a));
    benchmark::DoNotOptimize(a);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_leg_ik);

const RobotModel& kidsize() {
  static const RobotModel m =
      RobotModel::load(capstep::test::kKidsizeUrdf, capstep::test::kKidsizeRobotYaml);
  return m;
}

// A stepping foot's targets in the hip frame, one per 1 ms cycle: around the standing sole, the
// foot swinging +-2 cm sideways, lifting 2 cm and rolling +-0.05 rad at 1 Hz.
std::vector<Transform> gait_targets(const LegChain& leg, const RobotModel& m) {
  std::array<double, 6> q{};
  for (std::size_t k = 0; k < 6; ++k) q[k] = m.standing_pose()[static_cast<std::size_t>(leg.q_index[k])];
  Transform standing;
  leg_fk(leg, q, standing);
  std::vector<Transform> out(1000);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double ph = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(out.size());
    out[i].p = standing.p + Eigen::Vector3d(0.01 * std::sin(ph), 0.02 * std::sin(ph),
                                            0.01 * (1.0 - std::cos(ph)));
    out[i].R = Eigen::AngleAxisd(0.05 * std::sin(ph), Eigen::Vector3d::UnitX()).toRotationMatrix() *
               standing.R;
  }
  return out;
}

void BM_leg_ik_analytic_gait(benchmark::State& st) {
  const LegIkModel leg = make_leg_ik_model(model(), Foot::left);
  const std::vector<Transform> targets = gait_targets(make_leg_chain(model(), Foot::left), model());
  std::array<double, 6> a{};
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(leg_ik(leg, targets[i], a));
    benchmark::DoNotOptimize(a);
    i = (i + 1) % targets.size();
  }
}
BENCHMARK(BM_leg_ik_analytic_gait);

// Warm-started from the previous cycle's answer, as ModelLegIk runs it in the loop.
void numeric_gait(benchmark::State& st, const RobotModel& m) {
  const LegChain leg = make_leg_chain(m, Foot::left);
  const std::vector<Transform> targets = gait_targets(leg, m);
  const LegIkNumericParams params;
  std::array<double, 6> q{};
  for (std::size_t k = 0; k < 6; ++k) q[k] = m.standing_pose()[static_cast<std::size_t>(leg.q_index[k])];
  std::size_t i = 0;
  double iterations = 0.0;
  for (auto _ : st) {
    const LegIkResult r = leg_ik_numeric(leg, params, targets[i], q);
    iterations += r.iterations;
    benchmark::DoNotOptimize(q);
    i = (i + 1) % targets.size();
  }
  st.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
void BM_leg_ik_numeric_gait_teensize(benchmark::State& st) { numeric_gait(st, model()); }
BENCHMARK(BM_leg_ik_numeric_gait_teensize);
void BM_leg_ik_numeric_gait_kidsize(benchmark::State& st) { numeric_gait(st, kidsize()); }
BENCHMARK(BM_leg_ik_numeric_gait_kidsize);

// The worst case the loop can meet: a target far from the warm start (the first cycle, or after a
// reset), solved from the standing pose.
void BM_leg_ik_numeric_cold_kidsize(benchmark::State& st) {
  const LegChain leg = make_leg_chain(kidsize(), Foot::left);
  std::vector<Transform> targets = gait_targets(leg, kidsize());
  for (std::size_t i = 0; i < targets.size(); ++i) targets[i].p.z() += 0.03 * std::sin(0.37 * i);
  const LegIkNumericParams params;
  std::array<double, 6> standing{};
  for (std::size_t k = 0; k < 6; ++k) {
    standing[k] = kidsize().standing_pose()[static_cast<std::size_t>(leg.q_index[k])];
  }
  std::size_t i = 0;
  double iterations = 0.0;
  for (auto _ : st) {
    std::array<double, 6> q = standing;
    const LegIkResult r = leg_ik_numeric(leg, params, targets[(i * 37) % targets.size()], q);
    iterations += r.iterations;
    benchmark::DoNotOptimize(q);
    ++i;
  }
  st.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_leg_ik_numeric_cold_kidsize);

}  // namespace

BENCHMARK_MAIN();
