// Real-time factor of the 20-DOF robot in ODE, 1 ms physics step, through SimulatedHardware in
// lockstep (one benchmark iteration = one 1 ms control period: read, command, write).
//   sim_stand/<solver>/<iterations>/<actuation>: standing still, solver settings compared
//   sim_step_in_place: the open-loop stepping pattern (falls are counted and reset)
//   .../threads:2: one world per thread, two threads: total throughput (items_per_second)
//   sim_parallel_scaling/<stepping>: one world alone, then two worlds on two threads, alternated
//     (ABAB...) inside one run; counters: median real-time factor of each phase and their ratio
//     (the two-thread speed-up measured under the same machine load), CPU time per step
// Counters: rtf = simulated seconds per wall-clock second (summed over threads).
// Run interleaved with medians, as the machine is shared:
//   sim_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//             --benchmark_report_aggregates_only=true
#include "control/model/robot_model.hpp"
#include "sim/model_adapter.hpp"
#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"
#include "sim/stepping_pattern.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace capstep;

const sim::RobotDescription& robot() {
  static const sim::RobotDescription r = sim::describe_robot(
      control::RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml"));
  return r;
}

sim::SimConfig config(sim::Solver solver, int iterations, sim::Actuation actuation,
                      sim::ConstraintOrder order) {
  sim::SimConfig c = sim::load_sim_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/sim.yaml");
  c.physics.solver = solver;
  c.physics.iterations = iterations;
  c.physics.actuation = actuation;
  c.physics.constraint_order = order;
  return c;
}

void run(benchmark::State& state, const sim::SimConfig& cfg, bool stepping) {
  sim::Simulation s(robot(), cfg);
  sim::SimulatedHardware hw(s, sim::SimulatedHardwareOptions{});
  hw.configure();
  hw.activate();
  const sim::SteppingInPlace pattern(robot(), sim::SteppingParams{});
  ActuatorCommand cmd{};
  cmd.joint_count = static_cast<std::uint32_t>(robot().joints.size());
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < robot().joints.size(); ++j) {
    cmd.q_goal_rad[j] = robot().standing_q_rad[j];
    cmd.stiffness[j] = 1.0;
  }
  SensorFrame frame{};
  double t = 0.0;
  std::int64_t falls = 0;
  for (auto _ : state) {
    hw.read(frame, 0);
    if (stepping) pattern.command(t, cmd);
    hw.write(cmd, 0);
    t += 0.001;
    if (s.fall() != sim::FallReason::none) {
      state.PauseTiming();
      ++falls;
      s.reset_to_standing();
      t = 0.0;
      state.ResumeTiming();
    }
  }
  benchmark::DoNotOptimize(frame);
  state.SetItemsProcessed(state.iterations());
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.001,
                                             benchmark::Counter::kIsRate);
  state.counters["falls"] = static_cast<double>(falls);
}

void sim_stand(benchmark::State& state) {
  const auto solver = state.range(0) == 0 ? sim::Solver::quickstep : sim::Solver::dworldstep;
  const auto act =
      state.range(2) == 0 ? sim::Actuation::explicit_torque : sim::Actuation::implicit_motor;
  const auto order =
      state.range(3) == 0 ? sim::ConstraintOrder::random : sim::ConstraintOrder::fixed;
  run(state, config(solver, static_cast<int>(state.range(1)), act, order), false);
}

void sim_step_in_place(benchmark::State& state) {
  const sim::SimConfig c =
      sim::load_sim_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/sim.yaml");
  run(state, c, true);
}

void sim_stand_default(benchmark::State& state) {
  const sim::SimConfig c =
      sim::load_sim_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/sim.yaml");
  run(state, c, false);
}

// One world driven through SimulatedHardware, standing or stepping in place.
class Driven {
 public:
  Driven(const sim::SimConfig& cfg, std::uint64_t seed, bool stepping)
      : sim_(robot(), cfg), hw_(sim_, sim::SimulatedHardwareOptions{}), pattern_(robot(), {}),
        stepping_(stepping) {
    sim_.reset(seed);
    hw_.configure();
    hw_.activate();
    cmd_.joint_count = static_cast<std::uint32_t>(robot().joints.size());
    cmd_.torque_enable = true;
    for (std::size_t j = 0; j < robot().joints.size(); ++j) {
      cmd_.q_goal_rad[j] = robot().standing_q_rad[j];
      cmd_.stiffness[j] = 1.0;
    }
  }
  /// Runs `periods` 1 ms control periods; returns the calling thread's CPU seconds.
  double run(int periods) {
    const double cpu0 = thread_cpu_s();
    for (int i = 0; i < periods; ++i) {
      hw_.read(frame_, 0);
      if (stepping_) pattern_.command(t_, cmd_);
      hw_.write(cmd_, 0);
      t_ += 0.001;
      if (sim_.fall() != sim::FallReason::none) {
        ++falls_;
        sim_.reset_to_standing();
        t_ = 0.0;
      }
    }
    benchmark::DoNotOptimize(frame_);
    return thread_cpu_s() - cpu0;
  }
  std::int64_t falls() const { return falls_; }

 private:
  static double thread_cpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  sim::Simulation sim_;
  sim::SimulatedHardware hw_;
  sim::SteppingInPlace pattern_;
  bool stepping_;
  ActuatorCommand cmd_{};
  SensorFrame frame_{};
  double t_ = 0.0;
  std::int64_t falls_ = 0;
};

double wall_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The two-thread speed-up under one and the same machine load: rounds of (A) world 1 alone for
// `periods`, then (B) worlds 1 and 2 on two threads for `periods` each. Counters are medians over
// rounds: rtf_1w and rtf_2w (total simulated s per wall s), ratio = rtf_2w / rtf_1w,
// cpu_us_1w / cpu_us_2w = CPU time per 1 ms step (per thread), which shows whether the worlds
// contend inside ODE (it would grow) or only for the cores (wall time grows, CPU time does not);
// cpu_ratio = 2 cpu_us_1w / cpu_us_2w is the speed-up two free cores would give. Linux's
// autogroup scheduling gives a busy machine's CPU to sessions, not threads: with other sessions
// keeping both cores busy, the second thread adds no share and `ratio` stays near 1.
void sim_parallel_scaling(benchmark::State& state) {
  const bool stepping = state.range(0) != 0;
  // Rounds of ~0.2 s per phase: long enough that a thread's late start or one preemption costs
  // a few per cent of a phase, not a tenth of it.
  constexpr int kRounds = 11;
  constexpr int kPeriods = 6000;
  const sim::SimConfig c =
      sim::load_sim_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/sim.yaml");
  Driven a(c, 1, stepping);
  Driven b(c, 2, stepping);
  a.run(200);  // warm caches and ODE's step memory
  b.run(200);
  std::vector<double> rtf1, rtf2, cpu1, cpu2;
  for (auto _ : state) {
    double total = 0.0;
    for (int r = 0; r < kRounds; ++r) {
      double t0 = wall_s();
      const double ca = a.run(kPeriods);
      double t1 = wall_s();
      rtf1.push_back(kPeriods * 1e-3 / (t1 - t0));
      cpu1.push_back(ca / kPeriods * 1e6);
      total += t1 - t0;
      double cb = 0.0;
      t0 = wall_s();
      std::thread other([&] { cb = b.run(kPeriods); });
      const double ca2 = a.run(kPeriods);
      other.join();
      t1 = wall_s();
      rtf2.push_back(2.0 * kPeriods * 1e-3 / (t1 - t0));
      cpu2.push_back(0.5 * (ca2 + cb) / kPeriods * 1e6);
      total += t1 - t0;
    }
    state.SetIterationTime(total);
  }
  state.counters["rtf_1w"] = median(rtf1);
  state.counters["rtf_2w"] = median(rtf2);
  state.counters["ratio"] = median(rtf2) / median(rtf1);
  state.counters["cpu_us_1w"] = median(cpu1);
  state.counters["cpu_us_2w"] = median(cpu2);
  // The speed-up two free cores would give: 2 worlds at the 2-thread CPU cost per step.
  state.counters["cpu_ratio"] = 2.0 * median(cpu1) / median(cpu2);
  state.counters["falls"] = static_cast<double>(a.falls() + b.falls());
}

// Solver table: (solver 0 = quickstep / 1 = dworldstep, iterations, actuation 0 = explicit /
// 1 = implicit motor, constraint order 0 = random / 1 = fixed).
BENCHMARK(sim_stand)
    ->ArgNames({"dworldstep", "iterations", "implicit", "fixed_order"})
    ->Args({0, 10, 0, 0})
    ->Args({0, 15, 0, 0})
    ->Args({0, 20, 0, 0})
    ->Args({0, 30, 0, 0})
    ->Args({0, 50, 0, 0})
    ->Args({0, 20, 1, 0})
    ->Args({0, 12, 0, 1})
    ->Args({0, 16, 0, 1})
    ->Args({0, 20, 0, 1})
    ->Args({1, 20, 0, 0})
    ->UseRealTime()
    ->MinTime(1.0);
// The shipped configuration, one thread and one world per thread on two threads.
BENCHMARK(sim_stand_default)->UseRealTime()->MinTime(2.0)->Threads(1)->Threads(2);
BENCHMARK(sim_step_in_place)->UseRealTime()->MinTime(2.0)->Threads(1)->Threads(2);
BENCHMARK(sim_parallel_scaling)->ArgName("stepping")->Arg(0)->Arg(1)->UseManualTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
