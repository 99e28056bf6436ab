#include "control/localization/motion_model.hpp"

#include <cmath>
#include <numbers>

namespace capstep::control {

std::array<double, 3> motion_noise_std(const MotionNoise& noise,
                                       const OdometryIncrement& u) noexcept {
  const double mag[3] = {std::abs(u.dx_m), std::abs(u.dy_m), std::abs(u.dtheta_rad)};
  std::array<double, 3> s{};
  for (int i = 0; i < 3; ++i) {
    s[i] = noise.base_std[i];
    for (int j = 0; j < 3; ++j) s[i] += noise.gain[i][j] * mag[j];
  }
  return s;
}

FieldPose compose(const FieldPose& pose, const OdometryIncrement& u) noexcept {
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  return {pose.x_m + c * u.dx_m - s * u.dy_m, pose.y_m + s * u.dx_m + c * u.dy_m,
          wrap_angle(pose.theta_rad + u.dtheta_rad)};
}

OdometryIncrement increment_between(const FieldPose& from, const FieldPose& to) noexcept {
  const double c = std::cos(from.theta_rad), s = std::sin(from.theta_rad);
  const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(to.theta_rad - from.theta_rad)};
}

OdometryIncrement chain(const OdometryIncrement& first, const OdometryIncrement& second) noexcept {
  const FieldPose end = compose(compose(FieldPose{}, first), second);
  return {end.x_m, end.y_m, end.theta_rad};
}

void sample_motion(const MotionNoise& noise, const OdometryIncrement& u, FieldPose& pose,
                   FilterRng& rng) noexcept {
  const std::array<double, 3> s = motion_noise_std(noise, u);
  const OdometryIncrement noisy{u.dx_m + s[0] * rng.normal(), u.dy_m + s[1] * rng.normal(),
                                u.dtheta_rad + s[2] * rng.normal()};
  pose = compose(pose, noisy);
}

}  // namespace capstep::control
