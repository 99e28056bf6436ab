// Gravity and inertial feed-forward torques. The maths and its sources are at the top of
// gravity_torque.hpp; the code below follows it line by line.
#include "control/actuation/gravity_torque.hpp"

#include <algorithm>

namespace capstep::control {

FeedForwardModel::FeedForwardModel(const RobotModel& model) noexcept
    : link_count(model.link_count()), dof(model.dof()), total_mass(model.total_mass()) {
  for (std::size_t l = 0; l < link_count; ++l) {
    const Link& link = model.link(l);
    parent[l] = link.parent;
    q_index[l] = link.parent_joint >= 0
                     ? model.joint(static_cast<std::size_t>(link.parent_joint)).q_index
                     : -1;
    mass[l] = link.mass;
    com_in_link[l] = link.com_in_link;
    inertia_about_com_in_link[l] = link.inertia_about_com_in_link;
    subtree_mass[l] = link.mass;
  }
  // Parents have smaller indices: one pass from the leaves accumulates the subtree masses.
  for (std::size_t l = link_count; l-- > 1;) {
    subtree_mass[static_cast<std::size_t>(parent[l])] += subtree_mass[l];
  }
  for (std::size_t j = 0; j < dof; ++j) {
    child_link[j] = model.joint(j).child_link;
    axis_in_child[j] = model.joint(j).axis_in_child;
  }
  for (const Foot f : {Foot::left, Foot::right}) {
    auto& path = on_support_path[static_cast<std::size_t>(f)];
    path.fill(false);
    for (int l = model.sole_link(f); l > 0; l = parent[static_cast<std::size_t>(l)]) {
      const int q = q_index[static_cast<std::size_t>(l)];
      if (q >= 0) path[static_cast<std::size_t>(q)] = true;
    }
  }
}

namespace {

constexpr std::size_t kLeft = static_cast<std::size_t>(Foot::left);
constexpr std::size_t kRight = static_cast<std::size_t>(Foot::right);

// Link origins, joint axes and (if wanted) mass-weighted CoMs in the trunk frame from the FK pass.
void gather_frames(const FeedForwardModel& m, const KinematicsData& kin,
                   FeedForwardData& d) noexcept {
  for (std::size_t l = 0; l < m.link_count; ++l) {
    const Transform X = kin.X_trunk_link[l];
    d.origin_in_trunk[l] = X.p;
    d.com_offset_in_trunk[l] = X.R * m.com_in_link[l];
    d.first_moment_in_trunk[l] = m.mass[l] * (X.p + d.com_offset_in_trunk[l]);
    const int q = m.q_index[l];
    if (q >= 0) d.axis_in_trunk[l] = X.R * m.axis_in_child[static_cast<std::size_t>(q)];
  }
}

}  // namespace

void gravity_torque(const FeedForwardModel& m, const KinematicsData& kin,
                    const Eigen::Vector3d& g_in_trunk, double share_left,
                    FeedForwardData& d) noexcept {
  const double s_left = std::clamp(share_left, 0.0, 1.0);
  gather_frames(m, kin, d);
  // First moments h = sum m c of every subtree, leaves first.
  for (std::size_t l = m.link_count; l-- > 1;) {
    d.first_moment_in_trunk[static_cast<std::size_t>(m.parent[l])] += d.first_moment_in_trunk[l];
  }
  const Eigen::Vector3d& h_body = d.first_moment_in_trunk[0];
  for (std::size_t j = 0; j < m.dof; ++j) {
    const auto c = static_cast<std::size_t>(m.child_link[j]);
    const Eigen::Vector3d& o = d.origin_in_trunk[c];
    const Eigen::Vector3d& a = d.axis_in_trunk[c];
    const double mass_distal = m.subtree_mass[c];
    const Eigen::Vector3d& h_distal = d.first_moment_in_trunk[c];
    // The distal subtree hangs on j; or, with the sole in the distal subtree, the rest of the body.
    const double tau_distal = -a.dot((h_distal - mass_distal * o).cross(g_in_trunk));
    const double tau_proximal =
        a.dot((h_body - h_distal - (m.total_mass - mass_distal) * o).cross(g_in_trunk));
    const double tau_left = m.on_support_path[kLeft][j] ? tau_proximal : tau_distal;
    const double tau_right = m.on_support_path[kRight][j] ? tau_proximal : tau_distal;
    d.tau_gravity_nm[j] = s_left * tau_left + (1.0 - s_left) * tau_right;
  }
}

void fixed_trunk_inverse_dynamics(const FeedForwardModel& m, const KinematicsData& kin,
                                  const double* dq, const double* qdd,
                                  FeedForwardData& d) noexcept {
  gather_frames(m, kin, d);
  d.omega_in_trunk[0].setZero();
  d.omega_dot_in_trunk[0].setZero();
  d.origin_acc_in_trunk[0].setZero();
  // Forward pass, parents first: velocities, accelerations, and each link's own force and moment.
  for (std::size_t l = 0; l < m.link_count; ++l) {
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), wd = Eigen::Vector3d::Zero();
    Eigen::Vector3d ao = Eigen::Vector3d::Zero();
    if (l > 0) {
      const auto p = static_cast<std::size_t>(m.parent[l]);
      const Eigen::Vector3d& wp = d.omega_in_trunk[p];
      const Eigen::Vector3d& wdp = d.omega_dot_in_trunk[p];
      const Eigen::Vector3d lever = d.origin_in_trunk[l] - d.origin_in_trunk[p];
      w = wp;
      wd = wdp;
      const int q = m.q_index[l];
      if (q >= 0) {
        const Eigen::Vector3d& a = d.axis_in_trunk[l];
        const auto qi = static_cast<std::size_t>(q);
        w += a * dq[qi];
        wd += a * qdd[qi] + wp.cross(a * dq[qi]);
      }
      ao = d.origin_acc_in_trunk[p] + wdp.cross(lever) + wp.cross(wp.cross(lever));
    }
    d.omega_in_trunk[l] = w;
    d.omega_dot_in_trunk[l] = wd;
    d.origin_acc_in_trunk[l] = ao;
    const Eigen::Vector3d& r = d.com_offset_in_trunk[l];
    const Eigen::Vector3d f = m.mass[l] * (ao + wd.cross(r) + w.cross(w.cross(r)));
    const Transform X = kin.X_trunk_link[l];
    const Eigen::Matrix3d I = X.R * m.inertia_about_com_in_link[l] * X.R.transpose();
    d.force_in_trunk[l] = f;
    d.moment_in_trunk[l] = I * wd + w.cross(I * w) + r.cross(f);
  }
  // Backward pass, children first: subtree force and moment about each joint, projected on its
  // axis (a link's children have larger indices, so its sums are complete when it is reached).
  for (std::size_t l = m.link_count; l-- > 1;) {
    const auto p = static_cast<std::size_t>(m.parent[l]);
    const int q = m.q_index[l];
    if (q >= 0) {
      d.tau_inertial_nm[static_cast<std::size_t>(q)] = d.axis_in_trunk[l].dot(d.moment_in_trunk[l]);
    }
    d.force_in_trunk[p] += d.force_in_trunk[l];
    d.moment_in_trunk[p] +=
        d.moment_in_trunk[l] +
        (d.origin_in_trunk[l] - d.origin_in_trunk[p]).cross(d.force_in_trunk[l]);
  }
}

void inertial_torque(const FeedForwardModel& m, const KinematicsData& kin, const double* dq,
                     const double* qdd, double share_left, FeedForwardData& d) noexcept {
  const double s_left = std::clamp(share_left, 0.0, 1.0);
  fixed_trunk_inverse_dynamics(m, kin, dq, qdd, d);
  for (std::size_t j = 0; j < m.dof; ++j) {
    // A leg joint's subtree swings freely only while the other foot carries the weight.
    const double weight = m.on_support_path[kLeft][j]    ? 1.0 - s_left
                          : m.on_support_path[kRight][j] ? s_left
                                                         : 1.0;
    d.tau_inertial_nm[j] *= weight;
  }
}

}  // namespace capstep::control
