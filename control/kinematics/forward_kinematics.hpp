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
#include <cstdint>

#include "control/kinematics/link_frames.hpp"
#include "control/model/robot_model.hpp"
#include "control/model/robot_state.hpp"

namespace capstep::control {

/// Per-link results of forward kinematics, sized from a model. Fixed capacity (no heap).
struct KinematicsData {
  /// Sizes everything and compiles the model's links into the step list the FK pass runs.
  explicit KinematicsData(const RobotModel& model) noexcept;

  std::size_t link_count = 0;
  std::size_t dof = 0;
  /// Pose of every link in the trunk frame: `X_trunk_link[i]` is a Transform.
  LinkPoses X_trunk_link;
  /// Angular and linear (link origin) velocity of every link relative to the trunk, in trunk
  /// coordinates (`[i]` is an Eigen::Vector3d); filled by the q, dq overload of forward_kinematics.
  LinkVectors omega_link_in_trunk;
  LinkVectors v_link_in_trunk;
  double total_mass = 0.0;
  Eigen::Vector3d com_in_trunk = Eigen::Vector3d::Zero();      ///< from center_of_mass
  Eigen::Vector3d com_vel_in_trunk = Eigen::Vector3d::Zero();  ///< from center_of_mass_velocity

  // ---- Internal to the FK pass (built by the constructor; not part of the results). ----

  /// Slot of sin_q/cos_q/dq_pad used by fixed joints: sin 0, cos 1, velocity 0.
  static constexpr std::size_t kFixedSlot = kMaxDof;
  /// One link of the pass, in evaluation order (parents first, limbs interleaved); step k writes
  /// frame slot k + 1. Fast steps (origin rotation identity, axis +-e_w; fixed joints with a
  /// pure-translation origin as w = 0, sin 0, cos 1) mix the parent's columns u, v and keep its
  /// column w where it is. General steps (any origin rotation or axis) take a slower path with
  /// u, v, w = 0, 1, 2 and store all three columns.
  struct alignas(32) Step {
    double t[4] = {0, 0, 0, 0};         ///< joint origin in the parent frame, order u, v, w
    double mass_com[4] = {0, 0, 0, 0};  ///< mass * com_in_link, order u, v, w
    double axis[4] = {0, 0, 0, 0};      ///< joint axis in the link frame (general steps)
    double mass = 0.0;
    double axis_sign = 1.0;   ///< fast steps: the axis is axis_sign * e_w
    std::int32_t parent = 0;  ///< frame slot of the parent (0 = trunk)
    std::int32_t q = static_cast<std::int32_t>(kFixedSlot);  ///< joint slot in sin_q/cos_q/dq_pad
    std::int32_t joint = -1;
    /// Byte offsets into X_trunk_link.slots: the parent's columns u, v, w and origin (where they
    /// are stored), this link's columns u, v and origin.
    std::int32_t off_pu = 0, off_pv = 0, off_pw = 0, off_pp = 0, off_fu = 0, off_fv = 0, off_fp = 0;
    bool general = false;
  };
  double inv_total_mass = 0.0;
  std::size_t step_count = 0;
  std::array<Step, kMaxLinks> steps{};
  alignas(32) double trunk_mass_com[4] = {0, 0, 0, 0};
  alignas(64) std::array<double, kMaxDof + 1> sin_q{};
  alignas(64) std::array<double, kMaxDof + 1> cos_q{};
  alignas(64) std::array<double, kMaxDof + 1> dq_pad{};
};

/// Poses of all links in the trunk frame for joint angles q (size model.dof()).
void forward_kinematics(const RobotModel& model, KinematicsData& data,
                        const JointVector& q) noexcept;

/// Poses plus link velocities relative to the trunk for joint angles q and velocities dq.
void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q,
                        const JointVector& dq) noexcept;

/// Whole-body CoM in the trunk frame (m). Precondition: forward_kinematics ran on `data` (which
/// accumulates the CoM in the same pass; this returns it).
const Eigen::Vector3d& center_of_mass(const RobotModel& model, KinematicsData& data) noexcept;

/// Whole-body CoM velocity relative to the trunk, in trunk coordinates (m/s); also refreshes
/// com_in_trunk. Precondition: the q, dq overload of forward_kinematics ran on `data`.
const Eigen::Vector3d& center_of_mass_velocity(const RobotModel& model,
                                               KinematicsData& data) noexcept;

}  // namespace capstep::control
