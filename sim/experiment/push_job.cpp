#include "sim/experiment/push_job.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <stdexcept>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_config.hpp"
#include "control/balance/balance_model_check.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "sim/experiment/push_segmenter.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/sim_config.hpp"

namespace capstep::sim {
namespace {

/// The robot, the controller and the bookkeeping of one job.
class PushJob {
 public:
  PushJob(const PushJobSpec& spec, const PushJobFiles& f, const PushProtocol& protocol)
      : spec_(spec),
        protocol_(protocol),
        model_(control::RobotModel::load(f.urdf, f.robot_config)),
        balance_(load_balance(f.balance_config, spec.controller, model_)),
        rig_(model_, balance_,
             f.actuation_config.empty() ? control::neutral_actuation_config(model_)
                                        : control::load_actuation_config(f.actuation_config, model_),
             load_sim_config(f.sim_config), spec.seed),
        // The job ends each window itself (close() or a fall): at most max_window_s plus the
        // phase wait (at most the slowest step, run_to_random_phase).
        segmenter_({balance_.controller.omega, balance_.controller.alpha,
                    std::max(protocol.recovery_s, protocol.max_window_s) + phase_wait_cap() + 1.0,
                    0.01, 0.005, protocol.recovered_excess_j_kg,
                    balance_.controller.identified_pivot}),
        rng_(spec.seed) {}

  double step_period() const { return 2.0 * control::nominal_half_step_time(balance_.controller); }
  /// Longest wait for the drawn gait phase: the slowest step the gait can take.
  double phase_wait_cap() const {
    return std::max(2.0 * step_period(), balance_.gait.max_step_time);
  }

  static control::BalanceConfig load_balance(const std::string& path, const std::string& mode,
                                             const control::RobotModel& model) {
    control::BalanceConfig c = control::load_balance_config(path, model);
    if (!control::parse_balance_mode(mode, c.mode))
      throw std::invalid_argument("unknown controller '" + mode + "'");
    return c;
  }

  /// Steps the closed loop for `seconds`, feeding the segmenter the true lateral state in the
  /// frame of the gait's support sole (docs/push_experiment.md); false as soon as the robot falls.
  bool run_for(double seconds) {
    return run_until(seconds, [] { return false; });
  }

  /// As run_for, but stops early (true) once `done()` holds after a cycle.
  template <class Done>
  bool run_until(double seconds, const Done& done) {
    const long cycles = rig_.periods(seconds);
    for (long i = 0; i < cycles; ++i) {
      const control::CycleRecord& r = rig_.step();
      const LateralState s = rig_.true_lateral_state();
      segmenter_.on_cycle({r.t_s, s.y_m, s.ydot_m_s, r.support_sign, prev_exchanged_});
      prev_exchanged_ = (r.flags & control::kCycleExchanged) != 0;
      if (rig_.fell()) return false;
      if (done()) return true;
    }
    return true;
  }

  /// The recovery window after a push: recovery_s, then on until the robot has recovered (or the
  /// window is max_window_s long), then on to a uniformly drawn gait phase, where the next push
  /// lands. False if the robot fell in it.
  bool recover(double& window_s, bool& recovered) {
    const double t0 = rig_.simulation().time_s();
    if (!run_for(protocol_.recovery_s)) return false;
    const double rest = protocol_.max_window_s - protocol_.recovery_s;
    const auto calm = [&] { return segmenter_.calm_steps() >= protocol_.recovered_steps; };
    // A robot the temperature guard stopped takes no more steps to calm down with: the window
    // ends unrecovered and the next push waits for it to walk again (wait_while_cooling).
    const auto calm_or_holding = [&] { return calm() || holding(); };
    if (!calm_or_holding() && rest > 0.0 && !run_until(rest, calm_or_holding)) return false;
    recovered = calm();
    const bool up = run_to_random_phase();
    window_s = rig_.simulation().time_s() - t0;
    return up;
  }

  /// Steps on until the gait reaches a phase drawn uniformly from [0, 1), so pushes hit every
  /// part of the step equally often. (A uniform time instead would weight the phases by how long
  /// the gait dwells in them, and the feedback controllers dwell late in the step: 48 % of
  /// timing_step's pushes fell in the last third of the step.) A robot that stands (the
  /// temperature guard) has no phase to wait for and ends the wait at once; the cap, the slowest
  /// step the gait can take, is a guard only. False if it fell.
  bool run_to_random_phase() {
    const double target = unit_(rng_);
    double previous = rig_.cycle().record().phase;
    const auto reached = [&] {
      const control::CycleRecord& r = rig_.cycle().record();
      if ((r.flags & control::kCycleWalking) == 0 || holding()) return true;
      const double now = r.phase;
      const bool wrapped = (r.flags & control::kCycleExchanged) != 0 || now < previous;
      const bool hit = wrapped ? (now >= target || previous < target) : (previous < target &&
                                                                         now >= target);
      previous = now;
      return hit;
    };
    return run_until(phase_wait_cap() + 2.0 * rig_.period_s(), reached);
  }

  bool holding() const {
    return (rig_.cycle().record().flags & control::kCycleThermalHold) != 0;
  }

  /// Pushes hit a walking robot: while the servo temperature guard holds it standing, wait, then
  /// step for the settling time again. False if the robot fell meanwhile or is still too hot
  /// after 10 min (the caller resets it, which cools the simulated servos).
  bool wait_while_cooling() {
    if (!holding()) return true;
    constexpr double kMaxCoolingS = 600.0;
    if (!run_until(kMaxCoolingS, [&] { return !holding(); }) || holding()) return false;
    return run_for(protocol_.settle_s) && run_to_random_phase();
  }

  /// Stand, step undisturbed for the settling time, then on to a uniformly drawn gait phase for
  /// the first push; starts again after a fall in any of it. The cycle
  /// stands (fresh, or reset after a fall) when this is called.
  void restart() {
    for (int attempt = 0; attempt < 20; ++attempt) {
      segmenter_.on_reset();
      prev_exchanged_ = false;
      if (run_for(protocol_.stand_s)) {
        rig_.cycle().set_walking(true);
        if (run_for(protocol_.settle_s) && run_to_random_phase()) return;
      }
      ++settle_falls_;
      rig_.reset_after_fall();
    }
    throw std::runtime_error("the robot falls while stepping undisturbed (" + spec_.controller +
                             "): check config/balance.yaml or run `capstep identify`");
  }

  std::vector<PushRecord> run(const std::function<void(std::uint64_t)>& progress,
                              PushJobStats* stats) {
    const auto t0 = std::chrono::steady_clock::now();
    std::uniform_real_distribution<double> impulse(-protocol_.max_impulse_n_s,
                                                   protocol_.max_impulse_n_s);
    std::vector<PushRecord> records;
    restart();
    int falls = 0;
    for (int k = 0; k < spec_.pushes; ++k) {
      const double J = impulse(rng_);
      if (!wait_while_cooling()) {
        ++settle_falls_;
        rig_.reset_after_fall();
        restart();
      }
      const double t = static_cast<double>(rig_.frame().stamp_ns) * 1e-9 + rig_.period_s();
      rig_.simulation().push_impulse(Eigen::Vector3d(0.0, J, 0.0));
      segmenter_.on_push(t, J, static_cast<double>(rig_.cycle().record().phase),
                         spec_.controller, spec_.run, k);
      // The window runs until the next push: a fall before it is this push's, so a push never
      // meets a robot still swaying from the one before (docs/push_experiment.md).
      double window_s = 0.0;
      bool recovered = false;
      const bool fell = !recover(window_s, recovered);
      const double t_end = static_cast<double>(rig_.frame().stamp_ns) * 1e-9;
      if (fell) {
        segmenter_.on_fall(t_end);
      } else {
        segmenter_.close(t_end);
      }
      auto r = segmenter_.take_finished();
      if (!r) throw std::logic_error("push segmenter lost a push");
      r->window_s = fell ? r->time_to_fall_s : window_s;
      r->recovered = recovered && !fell;
      records.push_back(std::move(*r));
      if (fell) {
        ++falls;
        rig_.reset_after_fall();
        restart();
      }
      if (progress) progress(static_cast<std::uint64_t>(k + 1));
    }
    if (stats) {
      stats->pushes = spec_.pushes;
      stats->falls = falls;
      stats->simulated_s = rig_.simulation().time_s();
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
  LockstepRig rig_;
  PushSegmenter segmenter_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  bool prev_exchanged_ = false;
  int settle_falls_ = 0;
};

}  // namespace

std::vector<PushRecord> run_push_job(const PushJobSpec& spec, const PushJobFiles& files,
                                     const PushProtocol& protocol,
                                     const std::function<void(std::uint64_t)>& progress,
                                     PushJobStats* stats) {
  auto job = std::make_unique<PushJob>(spec, files, protocol);
  return job->run(progress, stats);
}

}  // namespace capstep::sim
