#include "control/motion/trapezoid.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

double Trapezoid::path(double t) const noexcept {
  if (t <= 0.0) return 0.0;
  if (t >= duration_s) return distance;
  if (t < t_accel) return 0.5 * accel * t * t;
  const double t_decel = duration_s - t_accel;
  if (t <= t_decel) return 0.5 * accel * t_accel * t_accel + peak_v * (t - t_accel);
  const double r = duration_s - t;  // mirror of the acceleration
  return distance - 0.5 * accel * r * r;
}

double fastest_time(double distance, double v, double a) noexcept {
  if (distance <= v * v / a) return 2.0 * std::sqrt(distance / a);
  return distance / v + v / a;
}

Trapezoid plan_fastest(double distance, double v, double a) noexcept {
  Trapezoid p;
  p.distance = distance;
  p.accel = a;
  if (distance <= v * v / a) {  // triangle: top speed sqrt(a D) < v
    p.t_accel = std::sqrt(distance / a);
    p.peak_v = a * p.t_accel;
    p.duration_s = 2.0 * p.t_accel;
  } else {
    p.t_accel = v / a;
    p.peak_v = v;
    p.duration_s = distance / v + v / a;
  }
  return p;
}

Trapezoid plan_in_time(double distance, double duration_s, double v, double a) noexcept {
  const double t_min = fastest_time(distance, v, a);
  if (duration_s <= t_min) return plan_fastest(distance, v, a);
  Trapezoid p;
  p.distance = distance;
  p.accel = a;
  p.duration_s = duration_s;
  const double disc = std::max(0.0, a * a * duration_s * duration_s - 4.0 * a * distance);
  p.peak_v = std::min(v, 0.5 * (a * duration_s - std::sqrt(disc)));
  p.t_accel = p.peak_v / a;
  return p;
}

}  // namespace capstep::control
