#pragma once
/// Physical constants shared by the control code, defined once.

namespace capstep::control {

/// Standard gravity (m/s^2), ISO 80000-3.
inline constexpr double kStandardGravity = 9.80665;

}  // namespace capstep::control
