#pragma once
/// The mutable per-cycle robot state sized from a RobotModel before the loop starts: joint angles
/// and velocities in the model's joint order and the trunk attitude. Fixed capacity (no heap).
#include <Eigen/Core>

#include "control/model/robot_model.hpp"

namespace capstep::control {

/// A joint-space vector of fixed capacity kMaxDof, sized to model.dof(); never allocates.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;

struct RobotState {
  /// Sizes q and dq to model.dof(), all zero, trunk upright.
  explicit RobotState(const RobotModel& model)
      : q(JointVector::Zero(static_cast<Eigen::Index>(model.dof()))),
        dq(JointVector::Zero(static_cast<Eigen::Index>(model.dof()))) {}

  JointVector q;   ///< joint angles (rad), model joint order
  JointVector dq;  ///< joint velocities (rad/s)
  Eigen::Matrix3d R_world_trunk = Eigen::Matrix3d::Identity();      ///< estimated attitude
  Eigen::Vector3d omega_trunk_in_trunk = Eigen::Vector3d::Zero();   ///< trunk rate (rad/s)
};

/// The configured standing pose as a JointVector.
inline JointVector standing_pose(const RobotModel& model) {
  JointVector q(static_cast<Eigen::Index>(model.dof()));
  for (std::size_t i = 0; i < model.dof(); ++i) q[static_cast<Eigen::Index>(i)] = model.standing_pose()[i];
  return q;
}

}  // namespace capstep::control
