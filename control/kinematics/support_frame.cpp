#include "control/kinematics/support_frame.hpp"

#include <cmath>

namespace capstep::control {
namespace {

inline Transform sole(const RobotModel& model, const KinematicsData& kin, Foot f) noexcept {
  return kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(f))];
}

// Rz(-psi) applied to v.
inline Eigen::Vector3d unyaw(double c, double s, const Eigen::Vector3d& v) noexcept {
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
}

}  // namespace

void update_support_foot(const RobotModel& model, const KinematicsData& kin,
                         const Eigen::Matrix3d& R_world_trunk, double hysteresis_m,
                         SupportFrameData& out) noexcept {
  // Heights of the soles along gravity (world z) relative to the trunk origin.
  const double zl = R_world_trunk.row(2).dot(sole(model, kin, Foot::left).p);
  const double zr = R_world_trunk.row(2).dot(sole(model, kin, Foot::right).p);
  out.switched = false;
  if (!out.initialised) {
    out.support = zl <= zr ? Foot::left : Foot::right;
    out.initialised = true;
    return;
  }
  const double z_support = out.support == Foot::left ? zl : zr;
  const double z_other = out.support == Foot::left ? zr : zl;
  if (z_other < z_support - hysteresis_m) {
    out.support = other(out.support);
    out.switched = true;
    ++out.switch_count;
  }
}

void com_in_support_frame(const RobotModel& model, const KinematicsData& kin,
                          const Eigen::Matrix3d& R_world_trunk,
                          const Eigen::Vector3d& omega_trunk_in_trunk, double dt_s, double tau_s,
                          SupportFrameData& out) noexcept {
  const Eigen::Matrix3d& a = R_world_trunk;
  const std::size_t s_link = static_cast<std::size_t>(model.sole_link(out.support));
  const Transform& X_ts = kin.X_trunk_link[s_link];
  // Yaw of the support sole in the world: its x axis projected on the horizontal plane.
  const Eigen::Vector3d x_w = a * X_ts.R.col(0);
  const double h2 = x_w.x() * x_w.x() + x_w.y() * x_w.y();
  const double old_yaw = out.support_yaw_rad;
  const double psi = std::atan2(x_w.y(), x_w.x());
  const double c = std::cos(psi), s = std::sin(psi);
  // Yaw rate of the sole: omega_sole_world x x_w, projected.
  const Eigen::Vector3d w_sole_w = a * (omega_trunk_in_trunk + kin.omega_link_in_trunk[s_link]);
  const Eigen::Vector3d xdot_w = w_sole_w.cross(x_w);
  const double psi_dot = h2 > 1e-12 ? (x_w.x() * xdot_w.y() - x_w.y() * xdot_w.x()) / h2 : 0.0;

  const Eigen::Vector3d r_t = kin.com_in_trunk - X_ts.p;
  const Eigen::Vector3d d_w = a * r_t;
  const Eigen::Vector3d ddot_w =
      a * (omega_trunk_in_trunk.cross(r_t) + kin.com_vel_in_trunk - kin.v_link_in_trunk[s_link]);
  const Eigen::Vector3d z_cross_d(-d_w.y(), d_w.x(), 0.0);
  out.support_yaw_rad = psi;
  out.com_in_support = unyaw(c, s, d_w);
  out.com_vel_in_support_raw = unyaw(c, s, ddot_w - psi_dot * z_cross_d);
  const Eigen::Matrix3d R_yaw_inv = (Eigen::Matrix3d() << c, s, 0, -s, c, 0, 0, 0, 1).finished();
  out.R_support_trunk = R_yaw_inv * a;
  out.trunk_in_support = unyaw(c, s, a * (-X_ts.p));
  out.swing_sole_in_support =
      unyaw(c, s, a * (kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(other(out.support)))].p -
                       X_ts.p));
  // First-order low-pass; on a support change, carry the filter state into the new frame.
  if (out.switched) {
    const double dpsi = psi - old_yaw;
    const double cd = std::cos(dpsi), sd = std::sin(dpsi);
    out.com_vel_in_support = unyaw(cd, sd, out.com_vel_in_support);
  }
  const double alpha = tau_s > 0.0 ? dt_s / (tau_s + dt_s) : 1.0;
  if (!out.filter_initialised || alpha >= 1.0) {
    out.com_vel_in_support = out.com_vel_in_support_raw;
  } else {
    out.com_vel_in_support += alpha * (out.com_vel_in_support_raw - out.com_vel_in_support);
  }
  out.filter_initialised = true;
}

void update_proprioception(const RobotModel& model, const RobotState& state, double dt_s,
                           KinematicsData& kin, SupportFrameData& support) noexcept {
  const KinematicsParams& p = model.config().kinematics;
  forward_kinematics(model, kin, state.q, state.dq);
  center_of_mass_velocity(model, kin);
  update_support_foot(model, kin, state.R_world_trunk, p.support_hysteresis_m, support);
  com_in_support_frame(model, kin, state.R_world_trunk, state.omega_trunk_in_trunk, dt_s,
                       p.com_vel_filter_tau_s, support);
}

}  // namespace capstep::control
