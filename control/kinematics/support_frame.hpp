#pragma once
/// The paper's proprioception step (Perception section): apply the measured joint angles to the
/// kinematic model, rotate the model about the current support foot so that the trunk attitude
/// matches the IMU, and extract the CoM position and velocity in the support-foot frame.
///
/// Support frame S: origin at the support sole frame, z up (against gravity), x the sole's x axis
/// projected onto the horizontal plane (yaw psi of R_world_sole). With a = R_world_trunk from the
/// attitude estimator, c and s the CoM and support sole in the trunk frame (forward kinematics):
///   com_in_support     = Rz(-psi) a (c - s)
///   com_vel_in_support = Rz(-psi) [ a (omega x (c - s) + c_dot - s_dot) - psi_dot z x a (c - s) ]
/// with omega the trunk rate (gyro, trunk frame), c_dot and s_dot the velocities relative to the
/// trunk from the joint velocities, psi_dot the support sole's yaw rate (zero while it stands
/// still). Only a's tilt matters: the result does not depend on the estimated heading.
///
/// Velocity filter: the expression above uses the servos' velocity readings and the gyro, so it has
/// no differentiation lag; a first-order low-pass with time constant tau (config
/// kinematics.com_vel_filter_tau_s, default 5 ms) smooths the servo velocity quantisation and adds a
/// group delay of ~tau at low frequencies (tau = 0 disables it). The raw value stays available.
///
/// Support foot: the lower sole in the gravity-aligned frame; the other foot takes over only when it
/// is lower by more than the hysteresis (kinematics.support_hysteresis_m).
#include <Eigen/Core>
#include <cstdint>

#include "control/frames.hpp"
#include "control/kinematics/forward_kinematics.hpp"

namespace capstep::control {

/// State and results of the support-frame stage.
struct SupportFrameData {
  Foot support = Foot::left;
  bool initialised = false;         ///< a support foot has been chosen
  bool filter_initialised = false;  ///< the velocity filter holds a value
  bool switched = false;           ///< the support foot changed in the last update
  std::uint32_t switch_count = 0;
  double support_yaw_rad = 0.0;    ///< psi: yaw of the support sole in the world frame
  Eigen::Matrix3d R_support_trunk = Eigen::Matrix3d::Identity();
  Eigen::Vector3d trunk_in_support = Eigen::Vector3d::Zero();
  Eigen::Vector3d swing_sole_in_support = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_in_support = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_vel_in_support_raw = Eigen::Vector3d::Zero();  ///< unfiltered
  Eigen::Vector3d com_vel_in_support = Eigen::Vector3d::Zero();      ///< low-passed (tau)
};

/// Chooses the support foot (lower sole, with hysteresis) for the attitude R_world_trunk.
/// Precondition: forward_kinematics ran on `kin`. Loop function.
void update_support_foot(const RobotModel& model, const KinematicsData& kin,
                         const Eigen::Matrix3d& R_world_trunk, double hysteresis_m,
                         SupportFrameData& out) noexcept;

/// CoM position and velocity in the support frame of `out.support` (see the top of this file),
/// filtered with time constant tau_s over the cycle time dt_s. Precondition: the q, dq
/// forward_kinematics and center_of_mass_velocity ran on `kin`. Loop function.
void com_in_support_frame(const RobotModel& model, const KinematicsData& kin,
                          const Eigen::Matrix3d& R_world_trunk,
                          const Eigen::Vector3d& omega_trunk_in_trunk, double dt_s, double tau_s,
                          SupportFrameData& out) noexcept;

/// The whole kinematics stage of a cycle: forward kinematics with velocities, CoM and CoM
/// velocity, support foot, CoM in the support frame, with the parameters from model.config().
/// Uses state.q, state.dq, state.R_world_trunk, state.omega_trunk_in_trunk. Loop function.
void update_proprioception(const RobotModel& model, const RobotState& state, double dt_s,
                           KinematicsData& kin, SupportFrameData& support) noexcept;

}  // namespace capstep::control
