#pragma once
/// A bounded move of all joints from one pose to another, arriving together: the stand-up after
/// torque is enabled and the sit-down before it is disabled (`capstep run --hw real`).
///
/// The joint with the longest way, D = max_j |q_to_j - q_from_j|, follows a trapezoidal velocity
/// profile s(t) in [0, D] with |s'| <= v_max and |s''| <= a_max (a triangle when D < v_max^2 /
/// a_max); every joint follows the same profile scaled to its own way,
///   q_j(t) = q_from_j + (q_to_j - q_from_j) s(t) / D,
/// so no joint is faster than v_max or accelerates harder than a_max, and none jumps. Duration:
///   T = 2 sqrt(D / a_max)            when D <= v_max^2 / a_max,
///   T = D / v_max + v_max / a_max    otherwise.
/// Radians, seconds. Loop functions: plan() and sample() are noexcept and allocation-free.
#include <array>
#include <cstddef>

#include "control/motion/trapezoid.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

struct PoseRampLimits {
  double max_velocity_rad_s = 0.5;
  double max_acceleration_rad_s2 = 2.0;
};

class PoseRamp {
 public:
  using Pose = std::array<double, kMaxJoints>;

  /// Plans the move of joints 0..dof-1 (dof <= kMaxJoints). Preconditions: limits > 0.
  void plan(const Pose& q_from, const Pose& q_to, std::size_t dof,
            const PoseRampLimits& limits) noexcept;
  /// The pose `t_s` seconds after the start, clamped to [0, duration_s()]; joints at and past
  /// dof are left untouched.
  void sample(double t_s, Pose& q) const noexcept;
  double duration_s() const noexcept { return duration_s_; }
  bool finished(double t_s) const noexcept { return t_s >= duration_s_; }
  const Pose& target() const noexcept { return to_; }

 private:
  Pose from_{}, to_{};
  std::size_t dof_ = 0;
  Trapezoid profile_;  // along the longest joint's way D
  double duration_s_ = 0.0;
};

}  // namespace capstep::control
