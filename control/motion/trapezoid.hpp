#pragma once
/// One joint's rest-to-rest move over a distance D >= 0 on a trapezoidal velocity profile bounded
/// by |s'| <= v_max and |s''| <= a_max: the building block of PoseRamp and the keyframe player.
///
/// Fastest move (plan_fastest): accelerate at a_max to v_max, cruise, decelerate; a triangle when
///   D <= v_max^2 / a_max:  T = 2 sqrt(D / a_max),  otherwise  T = D / v_max + v_max / a_max.
/// Move in a given time T >= fastest_time (plan_in_time): accelerate at a_max to the peak v_p that
/// covers D in T, from D = v_p (T - v_p / a_max):
///   v_p = (a_max T - sqrt(a_max^2 T^2 - 4 a_max D)) / 2  (<= v_max because T >= the fastest T).
/// Radians (or metres) and seconds. Every function is noexcept and allocation-free (loop-safe).
namespace capstep::control {

struct Trapezoid {
  double distance = 0.0;  ///< D
  double accel = 1.0;     ///< a_max
  double peak_v = 0.0;    ///< the profile's top speed
  double t_accel = 0.0;   ///< time to reach peak_v
  double duration_s = 0.0;

  /// Position along the way at time t, in [0, distance] (clamped outside [0, duration_s]).
  double path(double t_s) const noexcept;
};

/// The shortest time a rest-to-rest move of `distance` takes within the bounds (both > 0).
double fastest_time(double distance, double v_max, double a_max) noexcept;
/// The fastest profile for `distance` (bounds > 0).
Trapezoid plan_fastest(double distance, double v_max, double a_max) noexcept;
/// The profile that takes exactly max(duration_s, fastest_time) for `distance` (bounds > 0).
Trapezoid plan_in_time(double distance, double duration_s, double v_max, double a_max) noexcept;

}  // namespace capstep::control
