#include "control/balance/step_learner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace capstep::control {
namespace {

// Cell index and fraction of x on a regular axis, clamped to the grid.
struct AxisPos {
  int i;
  double u;
};
AxisPos axis_pos(double x, double lo, double step, int nodes) noexcept {
  const double t = std::clamp((x - lo) / step, 0.0, static_cast<double>(nodes - 1));
  const int i = std::min(static_cast<int>(t), nodes - 2);
  return {i, t - i};
}

}  // namespace

std::string validate(const StepLearnerParams& p) {
  std::ostringstream err;
  if (!(p.y_max > p.y_min)) err << "y_max must exceed y_min; ";
  if (!(p.ydot_max > p.ydot_min)) err << "ydot_max must exceed ydot_min; ";
  if (p.y_nodes < 2 || p.y_nodes > 1000)
    err << "y_nodes = " << p.y_nodes << " must be in [2, 1000]; ";
  if (p.ydot_nodes < 2 || p.ydot_nodes > 1000) {
    err << "ydot_nodes = " << p.ydot_nodes << " must be in [2, 1000]; ";
  }
  if (!(p.eta > 0.0 && p.eta <= 1.0)) err << "eta = " << p.eta << " must be in (0, 1]; ";
  if (!(p.max_correction > 0.0)) err << "max_correction must be > 0; ";
  if (!(p.max_error > 0.0)) err << "max_error must be > 0; ";
  if (!(p.record_from_phase >= 0.0 && p.record_from_phase < 1.0)) {
    err << "record_from_phase = " << p.record_from_phase
        << " must be in [0, 1) (0: every state of the step, the paper's rule); ";
  }
  if (!(p.disturbance_energy >= 0.0)) err << "disturbance_energy must be >= 0 (0: off); ";
  return err.str();
}

StepLearner::StepLearner(const StepLearnerParams& params, double alpha)
    : params_(params), alpha_(alpha) {
  const std::string err = validate(params);
  if (!err.empty()) throw std::invalid_argument("step learner: " + err);
  if (!(alpha > 0.0)) throw std::invalid_argument("step learner: alpha must be > 0");
  dy_ = (params.y_max - params.y_min) / (params.y_nodes - 1);
  dyd_ = (params.ydot_max - params.ydot_min) / (params.ydot_nodes - 1);
  const std::size_t n = static_cast<std::size_t>(params.y_nodes) * params.ydot_nodes;
  f_.assign(n, 0.0);
  for (Visited& v : visited_) {
    v.weight.assign(n, 0.0);
    v.mark.assign(n, 0);
    v.list.assign(n, 0);
    v.count = 0;
  }
}

double StepLearner::correction(double ym, double ydm) const noexcept {
  if (!std::isfinite(ym) || !std::isfinite(ydm)) return 0.0;
  const AxisPos a = axis_pos(ym, params_.y_min, dy_, params_.y_nodes);
  const AxisPos b = axis_pos(ydm, params_.ydot_min, dyd_, params_.ydot_nodes);
  const int n = params_.ydot_nodes;
  const double* r0 = &f_[static_cast<std::size_t>(a.i) * n + b.i];
  const double* r1 = r0 + n;
  return (1 - a.u) * ((1 - b.u) * r0[0] + b.u * r0[1]) + a.u * ((1 - b.u) * r1[0] + b.u * r1[1]);
}

void StepLearner::touch(Visited& v, std::uint32_t vertex, double w) noexcept {
  if (!v.mark[vertex]) {
    v.mark[vertex] = 1;
    v.list[v.count++] = vertex;
  }
  if (params_.update_mode == LearnerUpdateMode::per_cell) {
    v.weight[vertex] = 1.0;
  } else {
    v.weight[vertex] += w;
  }
}

void StepLearner::drop(Visited& v) noexcept {
  for (std::size_t k = 0; k < v.count; ++k) {
    v.weight[v.list[k]] = 0.0;
    v.mark[v.list[k]] = 0;
  }
  v.count = 0;
}

void StepLearner::apply(Visited& v, double error) noexcept {
  const double e = std::clamp(error, -params_.max_error, params_.max_error);
  const double bound = params_.max_correction;
  for (std::size_t k = 0; k < v.count; ++k) {
    double& f = f_[v.list[k]];
    f = std::clamp(f + params_.eta * e * v.weight[v.list[k]], -bound, bound);
  }
  drop(v);
  ++stats_.updates;
}

void StepLearner::record(double ym, double ydm, bool remember) noexcept {
  if (!std::isfinite(ym) || !std::isfinite(ydm)) return;
  if (!have_sample_ || ym < min_y_) min_y_ = ym;
  have_sample_ = true;
  if (ym <= 0.0) crossed_ = true;
  if (!remember) return;

  // Remember the visited cell of this step.
  const double ty = (ym - params_.y_min) / dy_;
  const double td = (ydm - params_.ydot_min) / dyd_;
  if (ty < 0.0 || td < 0.0 || ty > params_.y_nodes - 1 || td > params_.ydot_nodes - 1) {
    ++stats_.out_of_range;
    return;
  }
  const AxisPos a = axis_pos(ym, params_.y_min, dy_, params_.y_nodes);
  const AxisPos b = axis_pos(ydm, params_.ydot_min, dyd_, params_.ydot_nodes);
  const auto n = static_cast<std::uint32_t>(params_.ydot_nodes);
  const std::uint32_t v00 = static_cast<std::uint32_t>(a.i) * n + static_cast<std::uint32_t>(b.i);
  Visited& cur = visited_[current_];
  touch(cur, v00, (1 - a.u) * (1 - b.u));
  touch(cur, v00 + 1, (1 - a.u) * b.u);
  touch(cur, v00 + n, a.u * (1 - b.u));
  touch(cur, v00 + n + 1, a.u * b.u);
}

void StepLearner::support_exchanged() noexcept {
  Visited& previous = visited_[current_ ^ 1];
  if (awaiting_) {
    if (have_sample_ && !crossed_) {
      stats_.last_apex = min_y_;
      stats_.last_error = min_y_ - alpha_;
      apply(previous, min_y_ - alpha_);
    } else {  // the step that settles it had no apex
      drop(previous);
      ++stats_.skipped_no_apex;
    }
  }
  current_ ^= 1;
  awaiting_ = visited_[current_ ^ 1].count > 0;
  drop(visited_[current_]);
  have_sample_ = false;
  crossed_ = false;
}

void StepLearner::disturbed() noexcept {
  ++stats_.disturbances;
  drop(visited_[current_]);
  drop(visited_[current_ ^ 1]);
  awaiting_ = false;
  have_sample_ = false;
  crossed_ = false;
}

void StepLearner::reset_step() noexcept {
  drop(visited_[0]);
  drop(visited_[1]);
  awaiting_ = false;
  have_sample_ = false;
  crossed_ = false;
}

void StepLearner::clear() noexcept {
  reset_step();
  std::fill(f_.begin(), f_.end(), 0.0);
  stats_ = {};
}

}  // namespace capstep::control
