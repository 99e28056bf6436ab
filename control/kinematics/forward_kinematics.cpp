#include "control/kinematics/forward_kinematics.hpp"

#include "control/kinematics/sincos.hpp"

namespace capstep::control {
namespace {

// Child rotation for a revolute joint: R_parent * R0 * Rot(axis, q). For the aligned kinds the
// origin is a pure translation, so only two columns of the parent's rotation mix.
inline void rotate(const Link& l, const Joint& j, const Eigen::Matrix3d& Rp, double s, double c,
                   Eigen::Matrix3d& R) noexcept {
  switch (l.fk_kind) {
    case FkKind::axis_x:
      R.col(0) = Rp.col(0);
      R.col(1) = c * Rp.col(1) + s * Rp.col(2);
      R.col(2) = c * Rp.col(2) - s * Rp.col(1);
      break;
    case FkKind::axis_y:
      R.col(0) = c * Rp.col(0) - s * Rp.col(2);
      R.col(1) = Rp.col(1);
      R.col(2) = s * Rp.col(0) + c * Rp.col(2);
      break;
    case FkKind::axis_z:
      R.col(0) = c * Rp.col(0) + s * Rp.col(1);
      R.col(1) = c * Rp.col(1) - s * Rp.col(0);
      R.col(2) = Rp.col(2);
      break;
    default: {  // general: Rodrigues, Rot = I + s K + (1 - c) K^2
      const Eigen::Vector3d& a = j.axis_in_child;
      Eigen::Matrix3d K;
      K << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
      const Eigen::Matrix3d rot = Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * (K * K);
      R.noalias() = Rp * (j.X_parent_child_zero.R * rot);
      break;
    }
  }
}

template <bool kVelocity>
inline void fk_pass(const RobotModel& model, KinematicsData& d, const JointVector& q,
                    const JointVector* dq) noexcept {
  sincos_batch(q.data(), d.sin_q.data(), d.cos_q.data(), model.dof());
  d.X_trunk_link[0] = Transform{};
  if constexpr (kVelocity) {
    d.omega_link_in_trunk[0].setZero();
    d.v_link_in_trunk[0].setZero();
  }
  const std::size_t n = model.link_count();
  for (std::size_t i = 1; i < n; ++i) {
    const Link& l = model.link(i);
    const Joint& j = model.joint(static_cast<std::size_t>(l.parent_joint));
    const std::size_t p = static_cast<std::size_t>(l.parent);
    const Transform& Xp = d.X_trunk_link[p];
    Transform& X = d.X_trunk_link[i];
    X.p.noalias() = Xp.p + Xp.R * j.X_parent_child_zero.p;
    if (l.fk_kind == FkKind::fixed) {
      X.R.noalias() = Xp.R * j.X_parent_child_zero.R;
    } else {
      const std::size_t k = static_cast<std::size_t>(j.q_index);
      rotate(l, j, Xp.R, d.sin_q[k], d.cos_q[k], X.R);
    }
    if constexpr (kVelocity) {
      const Eigen::Vector3d& wp = d.omega_link_in_trunk[p];
      d.v_link_in_trunk[i] = d.v_link_in_trunk[p] + wp.cross(X.p - Xp.p);
      if (l.fk_kind == FkKind::fixed) {
        d.omega_link_in_trunk[i] = wp;
      } else {
        const double qd = (*dq)[j.q_index];
        d.omega_link_in_trunk[i] = wp + (X.R * j.axis_in_child) * qd;
      }
    }
  }
}

}  // namespace

KinematicsData::KinematicsData(const RobotModel& model) noexcept
    : link_count(model.link_count()), dof(model.dof()), total_mass(model.total_mass()) {
  for (auto& w : omega_link_in_trunk) w.setZero();
  for (auto& v : v_link_in_trunk) v.setZero();
}

void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q) noexcept {
  fk_pass<false>(model, data, q, nullptr);
}

void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q,
                        const JointVector& dq) noexcept {
  fk_pass<true>(model, data, q, &dq);
}

const Eigen::Vector3d& center_of_mass(const RobotModel& model, KinematicsData& data) noexcept {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const std::size_t n = model.link_count();
  for (std::size_t i = 0; i < n; ++i) {
    const Link& l = model.link(i);
    const Transform& X = data.X_trunk_link[i];
    sum += l.mass * (X.p + X.R * l.com_in_link);
  }
  data.com_in_trunk = sum / model.total_mass();
  return data.com_in_trunk;
}

const Eigen::Vector3d& center_of_mass_velocity(const RobotModel& model, KinematicsData& data) noexcept {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_v = Eigen::Vector3d::Zero();
  const std::size_t n = model.link_count();
  for (std::size_t i = 0; i < n; ++i) {
    const Link& l = model.link(i);
    const Transform& X = data.X_trunk_link[i];
    const Eigen::Vector3d r = X.R * l.com_in_link;
    sum += l.mass * (X.p + r);
    sum_v += l.mass * (data.v_link_in_trunk[i] + data.omega_link_in_trunk[i].cross(r));
  }
  data.com_in_trunk = sum / model.total_mass();
  data.com_vel_in_trunk = sum_v / model.total_mass();
  return data.com_vel_in_trunk;
}

}  // namespace capstep::control
