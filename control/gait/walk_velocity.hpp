#pragma once
/// The walking velocity command (v_x, v_y, omega_z) and its limits: what a behaviour asks for is
/// clamped to the robot's speeds and reached through bounded accelerations, so a jump in the
/// command never jumps the gait (config/balance.yaml, section `walk`). Trunk frame: x forward,
/// y left, omega_z about +z (left turn). All functions are noexcept and allocation-free.
#include <string>

namespace capstep::control {

struct WalkVelocity {
  double v_x = 0.0;      ///< [m/s] forward
  double v_y = 0.0;      ///< [m/s] to the left
  double omega_z = 0.0;  ///< [rad/s] turning left
};

struct WalkLimits {
  double max_forward_speed = 0.2;       ///< [m/s] |v_x|
  double max_sideways_speed = 0.1;      ///< [m/s] |v_y|
  double max_turn_rate = 0.5;           ///< [rad/s] |omega_z|
  double max_acceleration = 0.2;        ///< [m/s^2] per axis
  double max_angular_acceleration = 1;  ///< [rad/s^2]
};

/// Empty if usable, else a message naming the field.
std::string validate(const WalkLimits& l);

/// The command clamped to the limits (non-finite components become 0).
WalkVelocity clamp_to_limits(const WalkLimits& l, const WalkVelocity& v) noexcept;

/// `current` moved toward `target` by at most the limits' accelerations times dt [s].
WalkVelocity ramp_toward(const WalkLimits& l, const WalkVelocity& current,
                         const WalkVelocity& target, double dt) noexcept;

}  // namespace capstep::control
