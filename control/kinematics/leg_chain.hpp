#pragma once
/// One leg as a serial chain of six revolute joints from its hip frame to its sole, for leg IK of
/// any 6-DOF leg (control/kinematics/leg_ik_numeric.hpp) and for tests and benchmarks.
///
/// Hip frame: axes parallel to the trunk, origin at the hip pitch joint's origin at q = 0 (on the
/// hip pitch axis; where the three hip axes meet in one point, that point, as the analytic IK's).
/// Fixed joints anywhere in the leg are folded into the neighbouring revolute joint's origin.
///
/// Maths (URDF convention: a child frame is its joint origin followed by a rotation about the
/// axis, given in the child frame): with X_k = X_{k-1} O_k Rot(a_k, q_k), X_0 = identity (hip),
/// X_hip_sole = X_6 O_sole. The geometric Jacobian of the sole in the hip frame has the columns
///   J_k = [ w_k x (p_sole - o_k) ; w_k ],  w_k = R_k a_k,  o_k = p_k,
/// for a twist (linear velocity of the sole origin; angular velocity), both in the hip frame.
/// Loop functions (leg_fk, leg_jacobian) are noexcept and allocation-free.
#include <Eigen/Core>
#include <array>

#include "control/model/robot_model.hpp"

namespace capstep::control {

struct LegChain {
  Foot foot = Foot::left;
  std::array<int, 6> q_index{};  ///< hip yaw ... ankle roll (the model's leg order)
  Eigen::Vector3d hip_in_trunk = Eigen::Vector3d::Zero();
  /// Origin of joint k's child frame in the previous joint's child frame (the hip frame for k = 0)
  /// at q_k = 0, fixed joints folded in.
  std::array<Transform, 6> X_prev_joint{};
  std::array<Eigen::Vector3d, 6> axis_in_joint{};  ///< unit axis in joint k's child frame
  Transform X_ankle_sole;                          ///< sole frame in the last joint's child frame
  std::array<double, 6> lower_rad{}, upper_rad{};
  /// Hip-to-sole distance with every leg angle at zero (the straight leg) [m].
  double straight_hip_to_sole_m = 0.0;
};

/// Builds the chain of one leg (configure time; allocation-free, cannot fail on a loaded model).
LegChain make_leg_chain(const RobotModel& model, Foot foot);

/// Sole pose in the hip frame for the six leg angles. Loop function.
void leg_fk(const LegChain& leg, const std::array<double, 6>& q, Transform& X_hip_sole) noexcept;

/// Sole pose in the hip frame and the 6x6 geometric Jacobian (rows: linear, angular; hip frame).
void leg_jacobian(const LegChain& leg, const std::array<double, 6>& q, Transform& X_hip_sole,
                  Eigen::Matrix<double, 6, 6>& J) noexcept;

}  // namespace capstep::control
