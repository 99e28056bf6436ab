#pragma once
/// The linear motion model of the particles (paper, "Perception": "particles are updated using a
/// linear motion model"). An odometry increment u = (dx, dy, dtheta), measured in the robot frame
/// at the start of the increment, moves a particle at (x, y, theta) to
///   x'     = x + cos(theta) dx~ - sin(theta) dy~
///   y'     = y + sin(theta) dx~ + cos(theta) dy~
///   theta' = theta + dtheta~
/// with u~ = u + n, n ~ N(0, diag(sigma^2)) and, per component i,
///   sigma_i = base_std_i + sum_j gain_ij |u_j|
/// (config/localization.yaml `motion`), so the spread grows linearly with the motion as in the
/// NimbRo code's model. Loop-safe: noexcept, allocation-free.
#include <array>

#include "control/localization/filter_rng.hpp"
#include "control/localization/localization_config.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::control {

/// The standard deviation of each noisy component (dx, dy, dtheta) for increment `u`.
std::array<double, 3> motion_noise_std(const MotionNoise& noise,
                                       const OdometryIncrement& u) noexcept;

/// Moves `pose` by `u` with a draw of the noise (see top).
void sample_motion(const MotionNoise& noise, const OdometryIncrement& u, FieldPose& pose,
                   FilterRng& rng) noexcept;

/// Composes a pose with an increment without noise (also used by the simulator's walker).
FieldPose compose(const FieldPose& pose, const OdometryIncrement& u) noexcept;

/// The increment from `from` to `to` in the frame of `from` (compose(from, u) == to): turns two
/// cumulative odometry poses into the motion between them.
OdometryIncrement increment_between(const FieldPose& from, const FieldPose& to) noexcept;

/// The increment `first` then `second` as one (for a producer that could not deliver `first`).
OdometryIncrement chain(const OdometryIncrement& first, const OdometryIncrement& second) noexcept;

}  // namespace capstep::control
