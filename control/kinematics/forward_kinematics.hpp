#pragma once
/// Forward kinematics, centre of mass and centre-of-mass velocity of the whole robot, in the trunk
/// frame (the root link), after Pinocchio's forwardKinematics / centerOfMass.
///
/// Maths: for link i with parent p and joint angle q (axis a in i's frame, zero-pose origin
/// X_p_i0 = (R0, t)):  R_trunk_i = R_trunk_p R0 Rot(a, q),  p_i = p_p + R_trunk_p t.
/// Velocities relative to the trunk (the trunk itself is the reference, at rest):
///   omega_i = omega_p + R_trunk_i a dq,   v_i = v_p + omega_p x (p_i - p_p).
/// CoM:  c = sum m_i (p_i + R_i com_i) / M;  c_dot = sum m_i (v_i + omega_i x R_i com_i) / M,
/// accumulated in the same pass as the link poses.
/// Sines and cosines of all joints come from one batched, vectorised call (sincos.hpp).
///
/// All functions here are loop functions: noexcept, allocation-free, no locks.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "control/model/robot_model.hpp"
#include "control/model/robot_state.hpp"

namespace capstep::control {

/// Per-link results of forward kinematics, sized from a model. Fixed capacity (no heap).
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model) noexcept;

  std::size_t link_count = 0;
  std::size_t dof = 0;
  alignas(64) std::array<double, kMaxDof> sin_q{};
  alignas(64) std::array<double, kMaxDof> cos_q{};
  std::array<Transform, kMaxLinks> X_trunk_link{};  ///< pose of every link in the trunk frame
  /// Angular and linear (link origin) velocity of every link relative to the trunk, in trunk
  /// coordinates; filled by the q, dq overload of forward_kinematics.
  std::array<Eigen::Vector3d, kMaxLinks> omega_link_in_trunk{};
  std::array<Eigen::Vector3d, kMaxLinks> v_link_in_trunk{};
  double total_mass = 0.0;
  Eigen::Vector3d com_in_trunk = Eigen::Vector3d::Zero();      ///< from center_of_mass
  Eigen::Vector3d com_vel_in_trunk = Eigen::Vector3d::Zero();  ///< from center_of_mass_velocity

  /// Working copies with columns padded to four doubles (internal to the FK pass).
  struct alignas(32) Frame4 {
    Eigen::Vector4d c0, c1, c2, p;
  };
  std::array<Frame4, kMaxLinks> frame4{};
};

/// Poses of all links in the trunk frame for joint angles q (size model.dof()).
void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q) noexcept;

/// Poses plus link velocities relative to the trunk for joint angles q and velocities dq.
void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q,
                        const JointVector& dq) noexcept;

/// Whole-body CoM in the trunk frame (m). Precondition: forward_kinematics ran on `data` (which
/// accumulates the CoM in the same pass; this returns it).
const Eigen::Vector3d& center_of_mass(const RobotModel& model, KinematicsData& data) noexcept;

/// Whole-body CoM velocity relative to the trunk, in trunk coordinates (m/s); also refreshes
/// com_in_trunk. Precondition: the q, dq overload of forward_kinematics ran on `data`.
const Eigen::Vector3d& center_of_mass_velocity(const RobotModel& model, KinematicsData& data) noexcept;

}  // namespace capstep::control
