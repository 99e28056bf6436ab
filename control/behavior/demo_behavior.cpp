#include "control/behavior/demo_behavior.hpp"

namespace capstep::control {

DemoBehavior::DemoBehavior(const DemoBehaviorConfig &config)
    : config_(config), rng_(config.seed),
      gap_(config.push_interval_min_s, config.push_interval_max_s),
      impulse_(-config.max_impulse_n_s, config.max_impulse_n_s) {}

DemoBehaviorOutput DemoBehavior::update(const DemoBehaviorInput &in) noexcept {
  DemoBehaviorOutput out;
  if (!in.controller_running) {
    // Starting up or shutting down: the loop owns the joints; stand once it
    // hands them over.
    running_since_s_ = -1.0;
    mode_ = RobotMode::stand;
    out.mode = mode_;
    return out;
  }
  if (running_since_s_ < 0.0)
    running_since_s_ = in.now_s;
  if (config_.walk && mode_ == RobotMode::stand &&
      in.now_s - running_since_s_ >= config_.stand_s) {
    mode_ = RobotMode::walk;
    next_push_s_ = in.now_s + config_.first_push_delay_s + gap_(rng_);
  }
  out.mode = mode_;
  if (config_.pushes && mode_ == RobotMode::walk && in.now_s >= next_push_s_) {
    out.push = true;
    out.impulse_n_s = impulse_(rng_);
    next_push_s_ = in.now_s + gap_(rng_);
  }
  return out;
}

} // namespace capstep::control
