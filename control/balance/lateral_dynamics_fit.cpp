#include "control/balance/lateral_dynamics_fit.hpp"

#include <algorithm>

namespace capstep::control {

void LateralDynamicsFit::Sums::add(double xi, double yi, double w) noexcept {
  n += w;
  x += w * xi;
  y += w * yi;
  xx += w * xi * xi;
  xy += w * xi * yi;
  yy += w * yi * yi;
}

LateralDynamicsFit::LateralDynamicsFit(std::size_t guard) noexcept
    : guard_(std::min(guard, kMaxGuard)) {}

void LateralDynamicsFit::observe(double ym, double ydm, double t, bool single_support) noexcept {
  // Only a difference taken wholly within single support is fitted.
  const bool usable = have_prev_ && t > prev_t_ && prev_single_;
  const double x = 0.5 * (ym + prev_y_), ydd = usable ? (ydm - prev_ydot_) / (t - prev_t_) : 0.0;
  have_prev_ = true;
  prev_y_ = ym;
  prev_ydot_ = ydm;
  prev_t_ = t;
  prev_single_ = single_support;
  if (!usable || !single_support) return;
  // The first `guard` samples of a step are dropped at once; the last `guard` wait in a ring
  // until either the step ends (dropped) or newer samples push them out (kept).
  if (in_step_++ < guard_) return;
  if (guard_ == 0) {
    kept_.add(x, ydd, 1.0);
    return;
  }
  if (pending_n_ == guard_) {
    kept_.add(pending_[2 * pending_head_], pending_[2 * pending_head_ + 1], 1.0);
    pending_head_ = (pending_head_ + 1) % guard_;
    --pending_n_;
  }
  const std::size_t slot = (pending_head_ + pending_n_) % guard_;
  pending_[2 * slot] = x;
  pending_[2 * slot + 1] = ydd;
  ++pending_n_;
}

void LateralDynamicsFit::support_exchanged() noexcept {
  pending_n_ = 0;
  pending_head_ = 0;
  in_step_ = 0;
  have_prev_ = false;  // the next sample is in the new frame: no difference across the exchange
}

LateralDynamics LateralDynamicsFit::result() const noexcept {
  LateralDynamics d;
  const Sums& s = kept_;
  if (s.n < 3) return d;
  const double sxx = s.xx - s.x * s.x / s.n, sxy = s.xy - s.x * s.y / s.n,
               syy = s.yy - s.y * s.y / s.n;
  if (!(sxx > 0.0) || !(syy > 0.0)) return d;
  d.samples = static_cast<std::uint64_t>(s.n);
  d.k_1_s2 = sxy / sxx;
  const double intercept = (s.y - d.k_1_s2 * s.x) / s.n;
  d.centre_m = d.k_1_s2 != 0.0 ? -intercept / d.k_1_s2 : 0.0;
  d.r2 = sxy * sxy / (sxx * syy);
  return d;
}

}  // namespace capstep::control
