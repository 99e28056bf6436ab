#include "sim/experiment/push_job.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "control/balance/balance_config.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "sim/experiment/push_segmenter.hpp"
#include "sim/model_adapter.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"
#include "sim/world.hpp"

namespace capstep::sim {
namespace {

/// The robot, the controller and the bookkeeping of one job.
class PushRig {
 public:
  PushRig(const PushJobSpec& spec, const PushJobFiles& f, const PushProtocol& protocol)
      : spec_(spec),
        protocol_(protocol),
        model_(control::RobotModel::load(f.urdf, f.robot_config)),
        balance_(load_balance(f.balance_config, spec.controller)),
        sim_config_(load_sim_config(f.sim_config)),
        description_(describe_robot(model_)),
        sim_(description_, sim_config_),
        hw_(sim_, {Pacing::lockstep, 1.0 / model_.config().servo_rate_hz}),
        cycle_(model_, balance_),
        segmenter_({balance_.controller.omega, balance_.controller.alpha, protocol.recovery_s,
                    0.01, 0.005}),
        rng_(spec.seed) {
    sim_.reset(spec.seed);
    hw_.configure();
    hw_.activate();
    for (const control::Foot foot_id : {control::Foot::left, control::Foot::right}) {
      const auto k = static_cast<std::size_t>(foot_id);
      const control::Link& sole = model_.link(static_cast<std::size_t>(model_.sole_link(foot_id)));
      const control::Link& foot = model_.link(static_cast<std::size_t>(sole.parent));
      const control::Transform& X = model_.joint(static_cast<std::size_t>(sole.parent_joint))
                                        .X_parent_child_zero;
      X_foot_sole_[k].linear() = X.R;
      X_foot_sole_[k].translation() = X.p;
      foot_body_[k] = body_index(foot.name);
    }
  }

  std::size_t body_index(const std::string& link_name) const {
    for (std::size_t b = 0; b < description_.bodies.size(); ++b)
      if (description_.bodies[b].name == link_name) return b;
    throw std::runtime_error("push job: no simulated body for link '" + link_name + "'");
  }

  /// The true lateral CoM state in the frame of the gait's support sole (support_sign +1: the
  /// right foot), z up, x the sole's x axis on the ground (docs/push_experiment.md).
  LateralSample true_lateral_state(const control::CycleRecord& r) const {
    const auto k = static_cast<std::size_t>(r.support_sign > 0 ? control::Foot::right
                                                               : control::Foot::left);
    const Eigen::Isometry3d X_world_sole = sim_.world().link_pose(foot_body_[k]) * X_foot_sole_[k];
    const Eigen::Vector3d x = X_world_sole.linear().col(0);
    const double psi = std::atan2(x.y(), x.x());
    const Eigen::Vector2d lateral(-std::sin(psi), std::cos(psi));  // support frame y in the world
    const Eigen::Vector3d c = sim_.world().com() - X_world_sole.translation();
    const Eigen::Vector3d v = sim_.world().com_velocity();
    return {r.t_s, lateral.dot(c.head<2>()), lateral.dot(v.head<2>()), r.support_sign,
            prev_exchanged_};
  }

  static control::BalanceConfig load_balance(const std::string& path, const std::string& mode) {
    control::BalanceConfig c = control::load_balance_config(path);
    if (!control::parse_balance_mode(mode, c.mode))
      throw std::invalid_argument("unknown controller '" + mode + "'");
    return c;
  }

  /// Steps the closed loop for `seconds`; false as soon as the robot falls.
  bool run_for(double seconds) {
    const auto cycles = static_cast<long>(seconds / cycle_.period_s() + 0.5);
    for (long i = 0; i < cycles; ++i) {
      hw_.read(frame_, 0);
      const control::CycleRecord& r = cycle_.update(frame_, command_);
      hw_.write(command_, 0);
      segmenter_.on_cycle(true_lateral_state(r));
      prev_exchanged_ = (r.flags & control::kCycleExchanged) != 0;
      if (sim_.fall() != FallReason::none) return false;
    }
    return true;
  }

  /// Stand, then step undisturbed; repeats after a fall during settling.
  void restart() {
    for (int attempt = 0; attempt < 20; ++attempt) {
      cycle_.reset();
      segmenter_.on_reset();
      prev_exchanged_ = false;
      if (run_for(protocol_.stand_s)) {
        cycle_.set_walking(true);
        if (run_for(protocol_.settle_s)) return;
      }
      ++settle_falls_;
      sim_.reset_to_standing();
    }
    throw std::runtime_error("the robot falls while stepping undisturbed (" + spec_.controller +
                             "): check config/balance.yaml or run `capstep identify`");
  }

  std::vector<PushRecord> run(const std::function<void(std::uint64_t)>& progress,
                              PushJobStats* stats) {
    const auto t0 = std::chrono::steady_clock::now();
    std::uniform_real_distribution<double> impulse(-protocol_.max_impulse_n_s,
                                                   protocol_.max_impulse_n_s);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double step_period = 2.0 * control::nominal_half_step_time(balance_.controller);
    std::vector<PushRecord> records;
    restart();
    int falls = 0;
    for (int k = 0; k < spec_.pushes; ++k) {
      // A random gait phase: wait a uniform fraction of one step.
      run_for(unit(rng_) * step_period);
      const double J = impulse(rng_);
      const double t = static_cast<double>(frame_.stamp_ns) * 1e-9 + cycle_.period_s();
      sim_.push_impulse(Eigen::Vector3d(0.0, J, 0.0));
      segmenter_.on_push(t, J, static_cast<double>(cycle_.record().phase), spec_.controller, spec_.run, k);
      bool fell = !run_for(protocol_.recovery_s + 2 * cycle_.period_s());
      if (fell) segmenter_.on_fall(static_cast<double>(frame_.stamp_ns) * 1e-9);
      auto r = segmenter_.take_finished();
      if (!r) throw std::logic_error("push segmenter lost a push");
      records.push_back(std::move(*r));
      if (fell) {
        ++falls;
        sim_.reset_to_standing();
        restart();
      }
      if (progress) progress(static_cast<std::uint64_t>(k + 1));
    }
    if (stats) {
      stats->pushes = spec_.pushes;
      stats->falls = falls;
      stats->simulated_s = sim_.time_s();
      stats->wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      stats->omega_1_s = balance_.controller.omega;
      stats->alpha_m = balance_.controller.alpha;
      stats->delta_m = balance_.controller.delta;
    }
    return records;
  }

 private:
  PushJobSpec spec_;
  PushProtocol protocol_;
  control::RobotModel model_;
  control::BalanceConfig balance_;
  SimConfig sim_config_;
  RobotDescription description_;
  Simulation sim_;
  SimulatedHardware hw_;
  control::RobotCycle cycle_;
  PushSegmenter segmenter_;
  std::mt19937_64 rng_;
  SensorFrame frame_;
  ActuatorCommand command_;
  bool prev_exchanged_ = false;
  int settle_falls_ = 0;
  std::array<std::size_t, 2> foot_body_{};            // simulated body of each foot, Foot order
  std::array<Eigen::Isometry3d, 2> X_foot_sole_{};    // sole frame in the foot body
};

}  // namespace

std::vector<PushRecord> run_push_job(const PushJobSpec& spec, const PushJobFiles& files,
                                     const PushProtocol& protocol,
                                     const std::function<void(std::uint64_t)>& progress,
                                     PushJobStats* stats) {
  auto rig = std::make_unique<PushRig>(spec, files, protocol);
  return rig->run(progress, stats);
}

}  // namespace capstep::sim
