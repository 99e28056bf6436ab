#include "tools/process/cycle_replay_workload.hpp"

#include <Eigen/Core>
#include <cmath>

#include "sim/model_adapter.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"

namespace capstep::tools {
namespace {

// Records the frames the cycle sees while it steps on the spot in lockstep simulation.
std::vector<SensorFrame> record(const control::RobotModel& model,
                                const control::BalanceConfig& balance,
                                const CycleReplayOptions& o, std::uint64_t& falls) {
  sim::SimConfig sim_cfg = sim::load_sim_config(o.files.sim_config);
  sim_cfg.seed = o.seed;
  sim_cfg.validate();
  const sim::RobotDescription robot = sim::describe_robot(model);
  sim::Simulation simulation(robot, sim_cfg);
  simulation.reset(o.seed);
  const double period_s = 1.0 / model.config().servo_rate_hz;
  sim::SimulatedHardware hw(simulation, {sim::Pacing::lockstep, period_s});
  hw.configure();
  hw.activate();
  control::RobotCycle cycle(model, balance);
  SensorFrame frame;
  ActuatorCommand command;
  const auto settle = static_cast<long>(std::lround(0.5 / period_s));
  for (long i = 0; i < settle; ++i) {
    hw.read(frame, 0);
    cycle.update(frame, command);
    hw.write(command, 0);
  }
  cycle.set_walking(true);
  const auto n = static_cast<std::size_t>(std::max(1L, std::lround(o.record_s / period_s)));
  const auto push_every = static_cast<std::size_t>(std::max(1L, std::lround(o.push_every_s / period_s)));
  std::vector<SensorFrame> frames;
  frames.reserve(n);
  double sign = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    hw.read(frame, 0);
    frames.push_back(frame);
    cycle.update(frame, command);
    hw.write(command, 0);
    if (i > 0 && i % push_every == 0) {
      simulation.push_impulse(Eigen::Vector3d(0.0, sign * o.push_n_s, 0.0));
      sign = -sign;
    }
    if (simulation.fall() != sim::FallReason::none) {
      ++falls;
      simulation.reset(o.seed + falls);
      cycle.reset();
      cycle.set_walking(true);
    }
  }
  return frames;
}

}  // namespace

CycleReplayWorkload::CycleReplayWorkload(const CycleReplayOptions& options)
    : model_(control::RobotModel::load(options.files.urdf, options.files.robot_config)),
      balance_(control::load_balance_config(options.files.balance_config)),
      frames_(record(model_, balance_, options, falls_)),
      cycle_(model_, balance_) {
  cycle_.set_walking(true);
}

void CycleReplayWorkload::run_cycle(std::uint64_t cycle) noexcept {
  const std::size_t i = static_cast<std::size_t>(cycle % frames_.size());
  if (i == 0) {
    cycle_.reset();
    cycle_.set_walking(true);
  }
  const control::CycleRecord& r = cycle_.update(frames_[i], command_);
  if (r.flags & control::kCycleExchanged) ++steps_;
}

}  // namespace capstep::tools
