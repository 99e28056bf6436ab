#include "tools/process/cycle_replay_workload.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "control/balance/balance_model_check.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/sim_config.hpp"

namespace capstep::tools {
namespace {

// Records the frames the cycle sees while it steps on the spot in lockstep simulation.
std::vector<SensorFrame> record(const control::RobotModel& model,
                                const control::BalanceConfig& balance,
                                const CycleReplayOptions& o, std::uint64_t& falls) {
  sim::SimConfig sim_cfg = sim::load_sim_config(o.files.sim_config);
  sim_cfg.seed = o.seed;
  sim_cfg.validate();
  sim::LockstepRig rig(model, balance, sim_cfg, o.seed);
  const double period_s = rig.period_s();
  const auto settle = static_cast<long>(std::lround(0.5 / period_s));
  for (long i = 0; i < settle; ++i) rig.step();
  rig.cycle().set_walking(true);
  const auto n = static_cast<std::size_t>(std::max(1L, std::lround(o.record_s / period_s)));
  const auto push_every =
      static_cast<std::size_t>(std::max(1L, std::lround(o.push_every_s / period_s)));
  std::vector<SensorFrame> frames;
  frames.reserve(n);
  double sign = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    rig.step();
    frames.push_back(rig.frame());
    if (i > 0 && i % push_every == 0) {
      rig.simulation().push_impulse(Eigen::Vector3d(0.0, sign * o.push_n_s, 0.0));
      sign = -sign;
    }
    if (rig.fell()) {
      ++falls;
      rig.reset(o.seed + falls);
      rig.cycle().set_walking(true);
    }
  }
  return frames;
}

}  // namespace

CycleReplayWorkload::CycleReplayWorkload(const CycleReplayOptions& options)
    : model_(control::RobotModel::load(options.files.urdf, options.files.robot_config)),
      balance_(control::load_balance_config(options.files.balance_config, model_)),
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
