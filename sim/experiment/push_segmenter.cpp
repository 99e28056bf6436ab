#include "sim/experiment/push_segmenter.hpp"

#include <cmath>

namespace capstep::sim {

PushSegmenter::PushSegmenter(const PushSegmenterOptions& options)
    : o_(options),
      e_nom_(-0.5 * options.omega_1_s * options.omega_1_s * (options.alpha_m - options.pivot_m) *
             (options.alpha_m - options.pivot_m)) {}

double PushSegmenter::excess_energy(double y, double ydot) const noexcept {
  return std::abs(orbital_energy(y, ydot, o_.omega_1_s) - e_nom_);
}

void PushSegmenter::close_step() {
  if (step_n_ > 0) {
    const double e = std::abs(step_sum_ / static_cast<double>(step_n_) - e_nom_);
    if (active_) active_->step_excess_energy.push_back(e);
    last_step_excess_ = e;
    calm_steps_ = e < o_.calm_excess_j_kg ? calm_steps_ + 1 : 0;
  }
  step_sum_ = 0.0;
  step_n_ = 0;
}

void PushSegmenter::on_cycle(const LateralSample& s) {
  if (s.exchanged) close_step();
  if (!std::isfinite(s.y_m) || !std::isfinite(s.ydot_m_s)) return;
  // About the pivot (support frame): p mirrored into this support.
  const double y_pivot = s.y_m - s.support_sign * o_.pivot_m;
  step_sum_ += orbital_energy(y_pivot, s.ydot_m_s, o_.omega_1_s);
  ++step_n_;
  if (!active_) return;
  const double t = s.t_s - t_push_;
  const double ym = s.support_sign * s.y_m, ydm = s.support_sign * s.ydot_m_s;
  while (t >= next_energy_t_ - 1e-9) {
    active_->excess_energy_series.push_back(excess_energy(y_pivot, s.ydot_m_s));
    next_energy_t_ += o_.energy_dt_s;
  }
  if (t >= next_traj_t_ - 1e-9) {
    active_->trajectory.push_back({t, ym, ydm});
    next_traj_t_ += o_.trajectory_dt_s;
  }
  if (t >= o_.window_s) finish(false, s.t_s);
}

void PushSegmenter::on_push(double t_s, double impulse_n_s, double gait_phase,
                            const std::string& controller, int run, int push) {
  if (active_) finish(false, t_s);  // a new push ends the previous window early
  PushRecord r;
  r.controller = controller;
  r.run = run;
  r.push = push;
  r.impulse_n_s = impulse_n_s;
  r.gait_phase = gait_phase;
  r.energy_dt_s = o_.energy_dt_s;
  r.step_excess_energy.push_back(last_step_excess_ >= 0.0 ? last_step_excess_ : std::nan(""));
  active_ = std::move(r);
  // The pushed step counts only the samples after the impact.
  calm_steps_ = 0;
  step_sum_ = 0.0;
  step_n_ = 0;
  t_push_ = t_s;
  next_energy_t_ = 0.0;
  next_traj_t_ = 0.0;
}

void PushSegmenter::on_fall(double t_s) {
  if (active_) finish(true, t_s);
}

void PushSegmenter::close(double t_s) {
  if (active_) finish(false, t_s);
}

void PushSegmenter::on_reset() {
  calm_steps_ = 0;
  step_sum_ = 0.0;
  step_n_ = 0;
  last_step_excess_ = -1.0;
}

void PushSegmenter::finish(bool fell, double t_s) {
  if (!active_) return;
  active_->fell = fell;
  active_->time_to_fall_s = fell ? t_s - t_push_ : 0.0;
  finished_ = std::move(active_);
  active_.reset();
}

std::optional<PushRecord> PushSegmenter::take_finished() {
  auto r = std::move(finished_);
  finished_.reset();
  return r;
}

}  // namespace capstep::sim
