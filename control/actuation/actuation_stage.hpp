#pragma once
/// The compliant actuation stage of the loop: after the gait/motion stage has produced the joint
/// references q_ref, it sets each joint's stiffness from its role, computes the gravity
/// feed-forward for the current posture and weight distribution, and writes goal positions (with
/// the feed-forward substituted) or goal currents into the ActuatorCommand.
///
/// Per cycle, for joint j with role r_j, scale s_j = stiffness[r_j] of its config:
///   tau_ff_j = gravity_scale * tau_gravity_j   (gravity_torque.hpp; 0 if feed_forward is off)
///   position_substitution: q_goal_j = q_ref_j + tau_ff_j / (s_j K_s)   (servo_compliance.hpp)
///   goal_current:          q_goal_j = q_ref_j, goal_current_j = (|tau_ff_j| + margin) / k_t
/// Roles: arms and head (joints of neither leg, RobotModel::leg_joints) are always `stand`. While
/// standing (set_standing(true)) every joint is `stand`. Otherwise, with c = single_support_share:
/// share_left >= c: left leg stance, right leg swing; share_left <= 1 - c: right stance, left
/// swing; in between both legs double_support.
#include <Eigen/Core>
#include <array>

#include "control/actuation/actuation_config.hpp"
#include "control/actuation/gravity_torque.hpp"
#include "control/actuation/servo_compliance.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

class ActuationStage {
 public:
  /// Resolves everything from the model and config (configure time; no allocation after this).
  /// Precondition: `config` was loaded against `model`.
  ActuationStage(const RobotModel& model, const ActuationConfig& config) noexcept;

  /// One cycle. `kin`: forward_kinematics ran for the measured q (link poses in the trunk frame).
  /// `g_in_trunk`: gravity in the trunk frame (m/s^2), R_world_trunk^T (0, 0, -g). `share_left`:
  /// fraction of the weight on the left sole, [0, 1]. `q_ref`: model.dof() joint references (rad)
  /// from the gait/motion stage. Writes out.q_goal_rad, out.stiffness, out.goal_current_a and
  /// out.use_goal_current for joints 0..dof-1 and out.joint_count; leaves torque_enable alone.
  /// Loop function: noexcept, allocation-free.
  void update(const KinematicsData& kin, const Eigen::Vector3d& g_in_trunk, double share_left,
              const double* q_ref, ActuatorCommand& out) noexcept;

  /// A live change (control/actuation/actuation_edit.hpp): the stiffness scales, the gravity
  /// scale, the limp floor, the goal-current margin and the single-support share of `config`
  /// from the next update. Precondition: `config` was loaded against the same model and keeps
  /// the servo constants, the mode and the feed-forward switches this stage was built with (they
  /// are not live). Loop function: noexcept, allocation-free (a copy).
  void set_config(const ActuationConfig& config) noexcept;

  /// Standing still: every joint uses its `stand` scale (the default is walking roles). Loop-safe.
  void set_standing(bool standing) noexcept { standing_ = standing; }
  /// Stance-leg stiffness blended towards the stand scale by b in [0, 1] (1: the stand scale).
  void set_stance_blend(double b) noexcept { stance_blend_ = b > 0.0 ? (b < 1.0 ? b : 1.0) : 0.0; }
  bool standing() const noexcept { return standing_; }
  const ActuationConfig& config() const noexcept { return config_; }

  /// The feed-forward torque of the last update per joint (N m, after gravity_scale and the
  /// feed_forward switch, before the offset clamp), for logging.
  const std::array<double, kMaxDof>& tau_ff_nm() const noexcept { return tau_ff_nm_; }
  /// The role of each joint in the last update.
  const std::array<ActuationRole, kMaxDof>& roles() const noexcept { return roles_; }
  /// Servo constants per joint (configure-time results).
  const ServoJointParams& servo(std::size_t joint) const noexcept { return servo_[joint]; }
  const FeedForwardData& feed_forward() const noexcept { return data_; }

 private:
  FeedForwardModel ff_model_;
  FeedForwardData data_;
  ActuationConfig config_;
  std::size_t dof_ = 0;
  std::array<ServoJointParams, kMaxDof> servo_{};
  /// Which leg a joint belongs to: 0 left, 1 right, -1 neither.
  std::array<int, kMaxDof> leg_of_joint_{};
  std::array<double, kMaxDof> tau_ff_nm_{};
  std::array<ActuationRole, kMaxDof> roles_{};
  bool standing_ = false;
  double stance_blend_ = 0.0;
  bool any_feed_forward_ = false;  // configure time: skip the gravity pass when no joint uses it
};

}  // namespace capstep::control
