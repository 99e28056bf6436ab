#include "control/balance/lateral_trajectory_fit.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

LateralTrajectoryFit::LateralTrajectoryFit(std::size_t guard, std::size_t max_segment)
    : guard_(guard), t_(max_segment), y_(max_segment) {}

void LateralTrajectoryFit::observe(double ym, double t, bool single_support) noexcept {
  if (!single_support) {
    close_segment();
    return;
  }
  if (n_ > 0 && !(t > t_[n_ - 1])) return;  // repeated or out-of-order time: not integrable
  if (n_ == t_.size()) {
    ++dropped_;
    return;
  }
  t_[n_] = t;
  y_[n_] = ym;
  ++n_;
}

void LateralTrajectoryFit::support_exchanged() noexcept { close_segment(); }

void LateralTrajectoryFit::close_segment() noexcept {
  const std::size_t n = n_;
  n_ = 0;
  if (n < 2 * guard_ + 10) return;  // too short to say anything about curvature
  const std::size_t i0 = guard_, i1 = n - guard_;
  // Pass 1: the segment's integrals and the sums for projecting out [1, tau].
  // Regressors per sample: u = I2 (double integral of y), w = -tau^2 / 2, and the data y.
  double s1 = 0, st = 0, stt = 0, su = 0, sut = 0, sw = 0, swt = 0, sy = 0, syt = 0;
  double suu = 0, suw = 0, sww = 0, suy = 0, swy = 0, syy = 0;
  double i1_int = 0.0, i2_int = 0.0;
  const double t0 = t_[i0];
  for (std::size_t i = i0; i < i1; ++i) {
    if (i > i0) {
      const double dt = t_[i] - t_[i - 1];
      const double prev_i1 = i1_int;
      i1_int += 0.5 * (y_[i] + y_[i - 1]) * dt;
      i2_int += 0.5 * (i1_int + prev_i1) * dt;
    }
    const double tau = t_[i] - t0, u = i2_int, w = -0.5 * tau * tau, y = y_[i];
    s1 += 1;
    st += tau;
    stt += tau * tau;
    su += u;
    sut += u * tau;
    sw += w;
    swt += w * tau;
    sy += y;
    syt += y * tau;
    suu += u * u;
    suw += u * w;
    sww += w * w;
    suy += u * y;
    swy += w * y;
    syy += y * y;
  }
  // Projection onto [1, tau]: for series a, b the residual cross product is
  // sum(ab) - [sa, sat] G^-1 [sb, sbt]^T with G = [[s1, st], [st, stt]].
  const double det = s1 * stt - st * st;
  if (!(det > 0.0)) return;
  const auto proj = [&](double sa, double sat, double sb, double sbt) {
    return (sa * (stt * sb - st * sbt) + sat * (-st * sb + s1 * sbt)) / det;
  };
  aa_ += suu - proj(su, sut, su, sut);
  ab_ += suw - proj(su, sut, sw, swt);
  bb_ += sww - proj(sw, swt, sw, swt);
  ay_ += suy - proj(su, sut, sy, syt);
  by_ += swy - proj(sw, swt, sy, syt);
  yy_ += syy - proj(sy, syt, sy, syt);
  samples_ += i1 - i0;
  ++segments_;
}

LateralTrajectory LateralTrajectoryFit::result() const noexcept {
  LateralTrajectory r;
  const double det = aa_ * bb_ - ab_ * ab_;
  if (segments_ == 0 || !(det > 0.0) || !(yy_ > 0.0)) return r;
  const double c = (bb_ * ay_ - ab_ * by_) / det, q = (aa_ * by_ - ab_ * ay_) / det;
  // Residual sum of squares of the projected data: yy - 2 x^T A^T y + x^T A^T A x.
  const double ssr = std::max(0.0, yy_ - 2 * (c * ay_ + q * by_) +
                                       (c * c * aa_ + 2 * c * q * ab_ + q * q * bb_));
  r.samples = samples_;
  r.segments = segments_;
  r.c_1_s2 = c;
  r.pivot_m = c != 0.0 ? q / c : 0.0;
  r.r2 = 1.0 - ssr / yy_;
  r.rms_residual_m = std::sqrt(ssr / static_cast<double>(samples_));
  return r;
}

}  // namespace capstep::control
