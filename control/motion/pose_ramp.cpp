#include "control/motion/pose_ramp.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

void PoseRamp::plan(const Pose& q_from, const Pose& q_to, std::size_t dof,
                    const PoseRampLimits& limits) noexcept {
  from_ = q_from;
  to_ = q_to;
  dof_ = std::min(dof, kMaxJoints);
  distance_ = 0.0;
  for (std::size_t j = 0; j < dof_; ++j) distance_ = std::max(distance_, std::abs(to_[j] - from_[j]));
  const double v = limits.max_velocity_rad_s, a = limits.max_acceleration_rad_s2;
  accel_ = a;
  if (distance_ <= v * v / a) {  // triangle: top speed sqrt(a D) < v
    t_accel_ = std::sqrt(distance_ / a);
    peak_v_ = a * t_accel_;
    duration_s_ = 2.0 * t_accel_;
  } else {
    t_accel_ = v / a;
    peak_v_ = v;
    duration_s_ = distance_ / v + v / a;
  }
}

double PoseRamp::path(double t) const noexcept {
  if (t <= 0.0) return 0.0;
  if (t >= duration_s_) return distance_;
  if (t < t_accel_) return 0.5 * accel_ * t * t;
  const double t_decel = duration_s_ - t_accel_;
  if (t <= t_decel) return 0.5 * accel_ * t_accel_ * t_accel_ + peak_v_ * (t - t_accel_);
  const double r = duration_s_ - t;  // mirror of the acceleration
  return distance_ - 0.5 * accel_ * r * r;
}

void PoseRamp::sample(double t_s, Pose& q) const noexcept {
  const double u = distance_ > 0.0 ? path(t_s) / distance_ : 1.0;
  for (std::size_t j = 0; j < dof_; ++j) q[j] = from_[j] + (to_[j] - from_[j]) * u;
}

}  // namespace capstep::control
