#pragma once
/// Analytic inverse kinematics of a 6-DOF leg: sole pose in the hip frame -> hip yaw, hip roll,
/// hip pitch, knee, ankle pitch, ankle roll.
///
/// Structure required (checked by make_leg_ik_model): hip yaw about z, hip roll about x, hip pitch
/// about y with the three axes meeting at the hip centre; knee about y a thigh length a below;
/// ankle pitch about y a shank length b below the knee; ankle roll about x through the same
/// point; the sole frame an ankle height h below the ankle, axes parallel to the foot. Then
///   R_hip_sole = Rz(yaw) Rx(roll) Ry(hip_pitch) Ry(knee) Ry(ankle_pitch) Rx(ankle_roll)
/// and with p the ankle centre in the hip frame and d = |p|:
///   knee = pi - acos((a^2 + b^2 - d^2) / (2ab))                       (knee >= 0: bends backward)
///   r = R_hip_sole^T p;  ankle_roll = atan2(-r_y, -r_z)
///   ankle_pitch = atan2(r_x, sqrt(r_y^2 + r_z^2)) - atan2(a sin(knee), a cos(knee) + b)
///   M = R_hip_sole Rx(-ankle_roll) Ry(-(ankle_pitch + knee)) = Rz(yaw) Rx(roll) Ry(hip_pitch):
///   roll = asin(M_21), yaw = atan2(-M_01, M_11), hip_pitch = atan2(-M_20, M_22).
/// The solution is unique with knee >= 0, |roll|, |ankle_roll| < pi/2 and the hip above the ankle
/// as seen from the foot (the hip-ankle line within pi/2 of the foot's z after ankle pitch); other
/// branches (foot pitched past 90 deg) are not returned.
///
/// Reachability: d is clamped to the range the knee limits allow (straight knee: a + b); the ankle
/// then lies on the ray from the hip towards the requested point and the result says so. Angles
/// are clamped to the URDF limits, also reported.
#include <array>
#include <cstdint>

#include "control/model/robot_model.hpp"
#include "control/model/robot_state.hpp"

namespace capstep::control {

/// The leg's geometry, extracted from a RobotModel at configure time.
struct LegIkModel {
  Foot foot = Foot::left;
  std::array<int, 6> q_index{};                 ///< hip yaw ... ankle roll
  Eigen::Vector3d hip_in_trunk = Eigen::Vector3d::Zero();  ///< hip centre (trunk frame)
  double thigh_m = 0.0, shank_m = 0.0, ankle_height_m = 0.0;
  std::array<double, 6> lower_rad{}, upper_rad{};
  double reach_min_m = 0.0, reach_max_m = 0.0;  ///< hip-to-ankle distance the knee limits allow
};

/// Builds the IK model for one leg. Throws std::runtime_error naming the joint that does not fit
/// the required structure.
LegIkModel make_leg_ik_model(const RobotModel& model, Foot foot);

/// What leg_ik had to change to produce a valid answer.
struct LegIkResult {
  bool reach_clamped = false;    ///< the ankle was out of reach and was moved onto the boundary
  bool limits_clamped = false;   ///< at least one angle was clamped to its URDF limit
  std::uint8_t clamped_joints = 0;  ///< bit i: angle i (hip yaw = 0 ... ankle roll = 5) clamped
  double reach_error_m = 0.0;    ///< how far the ankle centre was moved by the reach clamp
  std::uint8_t iterations = 0;   ///< numerical IK (leg_ik_numeric.hpp): iterations used
  bool clamped() const noexcept { return reach_clamped || limits_clamped; }
};

/// Six leg angles (hip yaw ... ankle roll) placing the sole at X_hip_sole (hip frame: origin at the
/// hip centre, axes parallel to the trunk). Loop function: noexcept, no allocation.
LegIkResult leg_ik(const LegIkModel& leg, const Transform& X_hip_sole,
                   std::array<double, 6>& angles_rad) noexcept;

/// As leg_ik, with the sole pose in the trunk frame; writes the six angles into q at the leg's
/// joint indices (other entries untouched).
LegIkResult leg_ik_in_trunk(const LegIkModel& leg, const Transform& X_trunk_sole, JointVector& q) noexcept;

}  // namespace capstep::control
