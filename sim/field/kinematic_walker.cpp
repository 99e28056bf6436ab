#include "sim/field/kinematic_walker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "control/localization/motion_model.hpp"

namespace capstep::sim {

KinematicWalker::KinematicWalker(const control::FieldModel& field, const WalkerParams& params,
                                 std::uint64_t seed) noexcept
    : field_(field), params_(params), rng_(seed) {}

void KinematicWalker::reset(const control::FieldPose& pose) noexcept {
  pose_ = pose;
  for (int i = 0; i < 3; ++i) v_[i] = command_[i] = 0.0;
  until_next_command_s_ = 0.0;
  odometry_scale_ = 1.0 + params_.odometry_scale_sigma * rng_.normal();
}

control::FieldPose KinematicWalker::random_pose() noexcept {
  return {rng_.uniform(-field_.half_length_m(), field_.half_length_m()),
          rng_.uniform(-field_.half_width_m(), field_.half_width_m()),
          rng_.uniform(-std::numbers::pi, std::numbers::pi)};
}

control::OdometryIncrement KinematicWalker::walk(double duration_s) noexcept {
  control::OdometryIncrement odometry;
  double left = duration_s;
  while (left > 1e-12) {
    const double dt = std::min(left, params_.step_s);
    step(dt, odometry);
    left -= dt;
  }
  return odometry;
}

void KinematicWalker::step(double dt, control::OdometryIncrement& odometry) noexcept {
  until_next_command_s_ -= dt;
  if (until_next_command_s_ <= 0.0) {
    until_next_command_s_ = params_.command_interval_s;
    command_[0] = rng_.uniform(params_.speed_x_m_s[0], params_.speed_x_m_s[1]);
    command_[1] = rng_.uniform(params_.speed_y_m_s[0], params_.speed_y_m_s[1]);
    command_[2] = rng_.uniform(params_.turn_rate_rad_s[0], params_.turn_rate_rad_s[1]);
  }
  // Near the lines: walk forward, turning towards the centre spot.
  const double hl = field_.half_length_m() - params_.field_margin_m;
  const double hw = field_.half_width_m() - params_.field_margin_m;
  if (std::abs(pose_.x_m) > hl || std::abs(pose_.y_m) > hw) {
    const double to_centre = std::atan2(-pose_.y_m, -pose_.x_m);
    const double error = control::wrap_angle(to_centre - pose_.theta_rad);
    command_[0] = std::abs(error) < 0.5 ? params_.speed_x_m_s[1] : 0.0;
    command_[1] = 0.0;
    command_[2] = std::clamp(2.0 * error, params_.turn_rate_rad_s[0], params_.turn_rate_rad_s[1]);
  }
  const double limits[3] = {params_.acceleration_m_s2 * dt, params_.acceleration_m_s2 * dt,
                            params_.angular_acceleration_rad_s2 * dt};
  for (int i = 0; i < 3; ++i) v_[i] += std::clamp(command_[i] - v_[i], -limits[i], limits[i]);
  const control::OdometryIncrement truth{v_[0] * dt, v_[1] * dt, v_[2] * dt};
  pose_ = control::compose(pose_, truth);
  const double s = params_.odometry_sigma_per_m * std::sqrt(dt);
  const double speed = std::hypot(v_[0], v_[1]) + std::abs(v_[2]);
  // Noise grows with the motion (none while standing): per step sigma ~ speed sqrt(dt), so the
  // spread over a distance does not depend on the step size.
  const control::OdometryIncrement measured{
      odometry_scale_ * truth.dx_m + s * speed * rng_.normal(),
      odometry_scale_ * truth.dy_m + s * speed * rng_.normal(),
      odometry_scale_ * truth.dtheta_rad + s * speed * rng_.normal()};
  odometry = control::chain(odometry, measured);
}

}  // namespace capstep::sim
