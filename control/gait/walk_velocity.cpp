#include "control/gait/walk_velocity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace capstep::control {
namespace {

double clamp_finite(double x, double bound) noexcept {
  return std::isfinite(x) ? std::clamp(x, -bound, bound) : 0.0;
}

double step_toward(double from, double to, double max_step) noexcept {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

std::string validate(const WalkLimits& l) {
  std::ostringstream err;
  auto bounded = [&](const char* name, double v, double hi, const char* unit) {
    if (!(v >= 0.0 && v <= hi)) err << name << " must be in [0, " << hi << "] " << unit << "; ";
  };
  bounded("max_forward_speed", l.max_forward_speed, 2.0, "m/s");
  bounded("max_sideways_speed", l.max_sideways_speed, 1.0, "m/s");
  bounded("max_turn_rate", l.max_turn_rate, 5.0, "rad/s");
  if (!(l.max_acceleration > 0.0 && l.max_acceleration <= 20.0))
    err << "max_acceleration must be in (0, 20] m/s^2; ";
  if (!(l.max_angular_acceleration > 0.0 && l.max_angular_acceleration <= 50.0))
    err << "max_angular_acceleration must be in (0, 50] rad/s^2; ";
  return err.str();
}

WalkVelocity clamp_to_limits(const WalkLimits& l, const WalkVelocity& v) noexcept {
  return {clamp_finite(v.v_x, l.max_forward_speed), clamp_finite(v.v_y, l.max_sideways_speed),
          clamp_finite(v.omega_z, l.max_turn_rate)};
}

WalkVelocity ramp_toward(const WalkLimits& l, const WalkVelocity& current,
                         const WalkVelocity& target, double dt) noexcept {
  const double t = std::isfinite(dt) && dt > 0.0 ? dt : 0.0;
  const WalkVelocity goal = clamp_to_limits(l, target);
  return {step_toward(current.v_x, goal.v_x, l.max_acceleration * t),
          step_toward(current.v_y, goal.v_y, l.max_acceleration * t),
          step_toward(current.omega_z, goal.omega_z, l.max_angular_acceleration * t)};
}

}  // namespace capstep::control
