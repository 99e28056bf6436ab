#include "control/kinematics/leg_chain.hpp"

#include <Eigen/Geometry>

namespace capstep::control {
namespace {

Transform compose(const Transform& a, const Transform& b) {
  Transform c;
  c.R = a.R * b.R;
  c.p = a.p + a.R * b.p;
  return c;
}

// The chain's joints, root first: every joint from the trunk to `link`.
int chain_joints(const RobotModel& model, int link, std::array<int, kMaxModelJoints>& out) {
  int n = 0;
  for (int l = link; l > 0; l = model.link(static_cast<std::size_t>(l)).parent) {
    out[static_cast<std::size_t>(n++)] = model.link(static_cast<std::size_t>(l)).parent_joint;
  }
  for (int i = 0; i < n / 2; ++i) {
    std::swap(out[static_cast<std::size_t>(i)], out[static_cast<std::size_t>(n - 1 - i)]);
  }
  return n;
}

}  // namespace

LegChain make_leg_chain(const RobotModel& model, Foot foot) {
  LegChain leg;
  leg.foot = foot;
  leg.q_index = model.leg_joints(foot);
  std::array<int, kMaxModelJoints> joints{};
  const int n = chain_joints(model, model.sole_link(foot), joints);
  // Walk the chain, accumulating fixed origins into the next revolute joint's (or the sole's).
  Transform pending;  // trunk frame until the first revolute joint
  Transform X_trunk_at_zero;
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.joint(static_cast<std::size_t>(joints[static_cast<std::size_t>(i)]));
    pending = compose(pending, j.X_parent_child_zero);
    X_trunk_at_zero = compose(X_trunk_at_zero, j.X_parent_child_zero);
    if (j.type != JointType::revolute) continue;
    leg.X_prev_joint[k] = pending;
    leg.axis_in_joint[k] = j.axis_in_child;
    leg.lower_rad[k] = j.lower_rad;
    leg.upper_rad[k] = j.upper_rad;
    if (k == 2) leg.hip_in_trunk = X_trunk_at_zero.p;
    pending = Transform{};
    ++k;
  }
  leg.X_ankle_sole = pending;
  // The first origin was relative to the trunk; make it relative to the hip frame.
  leg.X_prev_joint[0].p -= leg.hip_in_trunk;
  Transform X;
  leg_fk(leg, {}, X);
  leg.straight_hip_to_sole_m = X.p.norm();
  return leg;
}

void leg_fk(const LegChain& leg, const std::array<double, 6>& q, Transform& X_hip_sole) noexcept {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < 6; ++k) {
    p += R * leg.X_prev_joint[k].p;
    R = R * leg.X_prev_joint[k].R *
        Eigen::AngleAxisd(q[k], leg.axis_in_joint[k]).toRotationMatrix();
  }
  X_hip_sole.p = p + R * leg.X_ankle_sole.p;
  X_hip_sole.R = R * leg.X_ankle_sole.R;
}

void leg_jacobian(const LegChain& leg, const std::array<double, 6>& q, Transform& X_hip_sole,
                  Eigen::Matrix<double, 6, 6>& J) noexcept {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 6> w, o;
  for (std::size_t k = 0; k < 6; ++k) {
    p += R * leg.X_prev_joint[k].p;
    R = R * leg.X_prev_joint[k].R;
    w[k] = R * leg.axis_in_joint[k];
    o[k] = p;
    R = R * Eigen::AngleAxisd(q[k], leg.axis_in_joint[k]).toRotationMatrix();
  }
  X_hip_sole.p = p + R * leg.X_ankle_sole.p;
  X_hip_sole.R = R * leg.X_ankle_sole.R;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    J.block<3, 1>(0, c) = w[k].cross(X_hip_sole.p - o[k]);
    J.block<3, 1>(3, c) = w[k];
  }
}

}  // namespace capstep::control
