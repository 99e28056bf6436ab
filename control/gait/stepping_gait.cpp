#include "control/gait/stepping_gait.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace capstep::control {

std::string validate(const SteppingGaitParams& p) {
  std::ostringstream err;
  if (!(p.hip_width > 0.0)) err << "hip_width must be > 0; ";
  if (!(p.leg_height > 0.0)) err << "leg_height must be > 0; ";
  if (!(p.step_height >= 0.0 && p.step_height < p.leg_height)) {
    err << "step_height must be in [0, leg_height); ";
  }
  if (!(std::abs(p.trunk_lean) <= 0.3)) err << "trunk_lean must be in [-0.3, 0.3] rad; ";
  if (!(p.sway_amplitude >= 0.0 && p.sway_amplitude < p.hip_width)) {
    err << "sway_amplitude must be in [0, hip_width); ";
  }
  if (p.sway_profile == SwayProfile::lip && !(p.lip_omega > 0.0 && p.lip_step_time > 0.0)) {
    err << "the lip sway profile needs omega > 0 and a step time > 0; ";
  }
  if (!(p.step_rate_filter_s >= 0.0 && p.step_rate_filter_s <= 2.0)) {
    err << "step_rate_filter_s must be in [0, 2] s; ";
  }
  if (!(p.min_step_time > 0.0)) err << "min_step_time must be > 0; ";
  if (!(p.max_step_time > p.min_step_time)) err << "max_step_time must exceed min_step_time; ";
  if (!(p.touchdown_hysteresis >= 0.0)) err << "touchdown_hysteresis must be >= 0; ";
  if (!(p.lift_start_phase >= 0.0 && p.lift_start_phase < 0.9)) {
    err << "lift_start_phase must be in [0, 0.9); ";
  }
  if (!(p.early_touchdown_phase > 0.0 && p.early_touchdown_phase <= 1.0)) {
    err << "early_touchdown_phase must be in (0, 1]; ";
  }
  if (!(p.sagittal_gain >= 0.0 && p.sagittal_gain <= 2.0)) {
    err << "sagittal_gain must be in [0, 2] (1: the swing foot lands on the capture point); ";
  }
  if (!(p.sagittal_max_step >= 0.0 && p.sagittal_max_step < p.leg_height)) {
    err << "sagittal_max_step must be in [0, leg_height); ";
  }
  if (!(p.sagittal_position_gain >= 0.0 && p.sagittal_position_gain <= 1.0)) {
    err << "sagittal_position_gain must be in [0, 1]; ";
  }
  return err.str();
}

SteppingGait::SteppingGait(const SteppingGaitParams& params) : params_(params) {
  const std::string err = validate(params);
  if (!err.empty()) throw std::invalid_argument("stepping gait: " + err);
  reset(1);
}

void SteppingGait::reset(int support_sign) noexcept {
  support_sign_ = support_sign >= 0 ? 1 : -1;
  const double l = support_sign_;
  phase_ = 0.0;
  time_in_step_ = 0.0;
  y_support0_ = -l * 0.5 * params_.hip_width;
  offset0_ = l * params_.hip_width;
  step_size_ = offset0_;
  x_support0_ = x_offset0_ = x_step_ = x_odometry_ = 0.0;
  stride_ = stride_sum_ = turn_ = 0.0;
  yaw_support_ = yaw_swing_ = yaw_support0_ = yaw_swing0_ = 0.0;
  // The support sole stands half a hip width to its side of the robot's pose.
  support_in_odom_ = {0.0, -l * 0.5 * params_.hip_width, 0.0};
  odometry_ = {};
  ++odometry_epoch_;
  phi_ = phi0_ = 0.0;
  rate_ = -1.0;
  support_held_ = false;
  write_feet();
}

void SteppingGait::exchange() noexcept {
  // The swing foot becomes the support foot where it stands now.
  const double new_support = y_swing_;
  const double old_support = y_support_;
  support_sign_ = -support_sign_;
  phase_ = 0.0;
  time_in_step_ = 0.0;
  y_support0_ = new_support;
  offset0_ = old_support - new_support;
  x_odometry_ += x_swing_ - x_support_;  // the new support foot, relative to the old one
  stride_sum_ += stride_;
  {
    // The new support sole relative to the old one, in the old sole's frame (the gait's targets
    // are in the trunk frame, where the old sole is yawed by yaw_support_).
    const double dx = x_swing_ - x_support_, dy = y_swing_ - y_support_;
    const double c = std::cos(yaw_support_), sn = std::sin(yaw_support_);
    const double rx = c * dx + sn * dy, ry = -sn * dx + c * dy;
    const Pose2d old_sole = support_in_odom_;
    const double co = std::cos(old_sole.yaw), so = std::sin(old_sole.yaw);
    support_in_odom_ = {old_sole.x + co * rx - so * ry, old_sole.y + so * rx + co * ry,
                        old_sole.yaw + (yaw_swing_ - yaw_support_)};
    odometry_ = {0.5 * (old_sole.x + support_in_odom_.x), 0.5 * (old_sole.y + support_in_odom_.y),
                 0.5 * (old_sole.yaw + support_in_odom_.yaw)};
  }
  yaw_support0_ = yaw_swing_;
  yaw_swing0_ = yaw_support_;
  x_support0_ = x_swing_;
  x_offset0_ = x_support_ - x_swing_;
  phi0_ = phi_;  // an early touchdown leaves some lean: it blends out, no jump
  support_held_ = false;
}

bool SteppingGait::update(double dt, const GaitCommand& cmd, double swing_sole_height) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) dt = 0.0;
  if (std::isfinite(cmd.step_size)) step_size_ = cmd.step_size;
  hold_allowed_ = cmd.hold_single_support;
  if (std::isfinite(cmd.stride)) stride_ = cmd.stride;
  if (std::isfinite(cmd.turn)) turn_ = cmd.turn;
  if (std::isfinite(cmd.sagittal_step)) {
    x_step_ = stride_ + std::clamp(cmd.sagittal_step, -params_.sagittal_max_step,
                                   params_.sagittal_max_step);
  }
  const double t = std::isfinite(cmd.T) ? std::max(cmd.T, 0.0) : 1.0;
  const double max_rate = 1.0 / params_.min_step_time;
  double rate = t > dt ? (1.0 - phase_) / t : (dt > 0.0 ? (1.0 - phase_) / dt : 0.0);
  rate = std::clamp(rate, 1.0 / params_.max_step_time, max_rate);
  if (params_.step_rate_filter_s > 0.0) {
    rate_ = rate_ < 0.0 ? rate : rate_ + (rate - rate_) * dt / (params_.step_rate_filter_s + dt);
    rate = rate_;
  }
  phase_ = std::min(phase_ + rate * dt, 1.0);
  time_in_step_ += dt;

  const bool touched = std::isfinite(swing_sole_height) &&
                       swing_sole_height < -params_.touchdown_hysteresis &&
                       phase_ >= params_.early_touchdown_phase;
  bool exchanged = false;
  if (phase_ >= 1.0) {
    write_feet();  // land the swing foot on the target before it takes the load
    exchange();
    exchanged = true;
  } else if (touched) {
    exchange();  // the foot met the ground early: it becomes the support where it is (last cycle)
    exchanged = true;
  }
  write_feet();
  return exchanged;
}

void SteppingGait::write_feet() noexcept {
  const double l = support_sign_;
  const double s = phase_;
  const double b = 0.5 * (1.0 - std::cos(M_PI * s));
  const double bump = std::sin(M_PI * s);
  if (params_.sway_profile == SwayProfile::lip) {
    // Distance of the trunk from the support foot on the swing side (mirrored), LIP-shaped from
    // where the step began to midway to the commanded touchdown.
    const double k = params_.lip_omega * params_.lip_step_time;
    const double d0 = -l * y_support0_, d1 = 0.5 * l * step_size_;
    const double d = (d0 * std::sinh(k * (1.0 - s)) + d1 * std::sinh(k * s)) / std::sinh(k);
    y_support_ = -l * d;
  } else {
    y_support_ = y_support0_ + (-l * 0.5 * params_.hip_width - y_support0_) * b +
                 l * params_.sway_amplitude * bump;
  }
  if (params_.single_support == SingleSupport::hold && hold_allowed_ &&
      s >= params_.lift_start_phase) {
    if (!support_held_) {
      y_support_held_ = y_support_;
      support_held_ = true;
    }
    y_support_ = y_support_held_;
  }
  // The swing foot moves over the ground only once it is lifted: while both feet are down
  // (s < lift_start_phase) it keeps its place relative to the support foot, else it would slide.
  const double a = params_.lift_start_phase;
  const double u = s > a ? (s - a) / (1.0 - a) : 0.0;
  const double bu = 0.5 * (1.0 - std::cos(M_PI * u));
  y_swing_ = y_support_ + offset0_ + (step_size_ - offset0_) * bu;
  // The stride moves the trunk over the support foot at a constant rate (from stride / 2 behind
  // the foot to stride / 2 ahead of it: no stop at each step); the rest of where the foot
  // landed returns under the hip as on the spot.
  x_support_ = (x_support0_ - 0.5 * stride_) * (1.0 - b) + 0.5 * stride_ - stride_ * s;
  yaw_support_ = yaw_support0_ + (-0.5 * turn_ - yaw_support0_) * b;
  // In double support the swing foot turns with the support foot (both on the ground).
  yaw_swing_ = yaw_swing0_ + (yaw_support_ - yaw_support0_) +
               (0.5 * turn_ - yaw_swing0_ - (yaw_support_ - yaw_support0_)) * bu;
  x_swing_ = x_support_ + x_offset0_ + (x_step_ - x_offset0_) * bu;
  z_swing_ = -params_.leg_height + params_.step_height * std::sin(M_PI * u);

  const double half = 0.5 * params_.hip_width;  // hip frames at y = +half (left), -half (right)
  FootTarget& support = feet_[static_cast<std::size_t>(support_leg())];
  FootTarget& swing =
      feet_[static_cast<std::size_t>(support_sign_ > 0 ? GaitLeg::left : GaitLeg::right)];
  const double support_hip_y = support_sign_ > 0 ? -half : half;
  // Trunk lean phi toward the stance leg (+x roll moves the trunk's top toward -y, the right leg
  // at l = +1): in the trunk frame the level ground and both feet turn by -phi about the hip
  // centre, R_x(-phi).
  const double phi = phi0_ * (1.0 - b) + l * params_.trunk_lean * bump;
  phi_ = phi;
  const double c = std::cos(phi), sn = std::sin(phi);
  auto place = [&](FootTarget& f, double x, double y, double z, double hip_y) {
    f.p_hip_sole = {x, c * y + sn * z - hip_y, -sn * y + c * z};
    f.roll = -phi;
  };
  place(support, x_support_, y_support_, -params_.leg_height, support_hip_y);
  place(swing, x_swing_, y_swing_, z_swing_, -support_hip_y);
  support.yaw = yaw_support_;
  swing.yaw = yaw_swing_;
}

}  // namespace capstep::control
