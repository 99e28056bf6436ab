// Real-time factor of the 20-DOF robot in ODE, 1 ms physics step, through SimulatedHardware in
// lockstep (one benchmark iteration = one 1 ms control period: read, command, write).
//   sim_stand/<solver>/<iterations>/<actuation>: standing still, solver settings compared
//   sim_step_in_place: the open-loop stepping pattern (falls are counted and reset)
//   .../threads:2: one world per thread, two threads: total throughput (items_per_second)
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

#include <string>

namespace {

using namespace capstep;

const sim::RobotDescription& robot() {
  static const sim::RobotDescription r = sim::describe_robot(
      control::RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml"));
  return r;
}

sim::SimConfig config(sim::Solver solver, int iterations, sim::Actuation actuation) {
  sim::SimConfig c = sim::load_sim_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/sim.yaml");
  c.physics.solver = solver;
  c.physics.iterations = iterations;
  c.physics.actuation = actuation;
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
  run(state, config(solver, static_cast<int>(state.range(1)), act), false);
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

// Solver table: (solver 0 = quickstep / 1 = dworldstep, iterations, actuation 0 = explicit /
// 1 = implicit motor).
BENCHMARK(sim_stand)
    ->ArgNames({"dworldstep", "iterations", "implicit"})
    ->Args({0, 10, 0})
    ->Args({0, 15, 0})
    ->Args({0, 20, 0})
    ->Args({0, 30, 0})
    ->Args({0, 50, 0})
    ->Args({0, 20, 1})
    ->Args({1, 20, 0})
    ->UseRealTime()
    ->MinTime(1.0);
// The shipped configuration, one thread and one world per thread on two threads.
BENCHMARK(sim_stand_default)->UseRealTime()->MinTime(2.0)->Threads(1)->Threads(2);
BENCHMARK(sim_step_in_place)->UseRealTime()->MinTime(2.0)->Threads(1)->Threads(2);

}  // namespace

BENCHMARK_MAIN();
