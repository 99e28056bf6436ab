#include "control/balance/alpha_delta_identifier.hpp"

#include <cmath>

namespace capstep::control {

void RunningStats::add(double x) noexcept {
  ++n;
  const double d = x - mean;
  mean += d / static_cast<double>(n);
  m2 += d * (x - mean);
}

double RunningStats::stddev() const noexcept {
  return n < 2 ? 0.0 : std::sqrt(m2 / static_cast<double>(n - 1));
}

void AlphaDeltaIdentifier::observe(double ym, double ydm, double time) noexcept {
  if (!std::isfinite(ym) || !std::isfinite(ydm)) return;
  const bool counting = steps_ >= static_cast<std::uint64_t>(skip_steps_);
  if (first_after_exchange_ && counting) in_.add(ym);
  first_after_exchange_ = false;
  if (!apex_seen_ && have_prev_ && prev_ydot_ < 0.0 && ydm >= 0.0) {
    apex_seen_ = true;
    const double apex = prev_y_ + (ym - prev_y_) * (-prev_ydot_) / (ydm - prev_ydot_);
    if (counting && apex > 0.0) apex_.add(apex);
  }
  prev_y_ = ym;
  prev_ydot_ = ydm;
  have_prev_ = true;
  last_time_ = time;
}

void AlphaDeltaIdentifier::support_exchanged() noexcept {
  const bool counting = steps_ >= static_cast<std::uint64_t>(skip_steps_);
  if (have_prev_ && counting) {
    out_.add(prev_y_);
    step_time_.add(last_time_ - step_start_);
  }
  ++steps_;
  step_start_ = last_time_;
  have_prev_ = false;
  apex_seen_ = false;
  first_after_exchange_ = true;
}

AlphaDeltaEstimate AlphaDeltaIdentifier::estimate() const noexcept {
  AlphaDeltaEstimate e;
  e.apex = apex_;
  e.delta_out = out_;
  e.delta_in = in_;
  e.step_time = step_time_;
  e.alpha = apex_.mean;
  e.delta = 0.5 * (out_.mean + in_.mean);
  return e;
}

}  // namespace capstep::control
