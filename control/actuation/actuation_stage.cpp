// The compliant actuation stage; the per-cycle law is stated at the top of actuation_stage.hpp.
#include "control/actuation/actuation_stage.hpp"

#include <algorithm>

namespace capstep::control {

ActuationStage::ActuationStage(const RobotModel& model, const ActuationConfig& config) noexcept
    : ff_model_(model), config_(config), dof_(model.dof()) {
  leg_of_joint_.fill(-1);
  for (const Foot f : {Foot::left, Foot::right}) {
    for (const int j : model.leg_joints(f)) {
      leg_of_joint_[static_cast<std::size_t>(j)] = static_cast<int>(f);
    }
  }
  for (std::size_t j = 0; j < dof_; ++j) {
    servo_[j] = make_servo_joint_params(model.joint(j).servo, config.joints[j].position_p_gain,
                                        config.joints[j].stall_current_a);
    any_feed_forward_ = any_feed_forward_ || config.joints[j].feed_forward;
  }
  any_feed_forward_ = any_feed_forward_ && config.gravity_scale > 0.0;
  roles_.fill(ActuationRole::stand);
}

void ActuationStage::set_config(const ActuationConfig& config) noexcept {
  config_ = config;
  bool any = false;
  for (std::size_t j = 0; j < dof_; ++j) any = any || config.joints[j].feed_forward;
  any_feed_forward_ = any && config.gravity_scale > 0.0;
}

void ActuationStage::update(const KinematicsData& kin, const Eigen::Vector3d& g_in_trunk,
                            double share_left, const double* q_ref, ActuatorCommand& out) noexcept {
  const double s_left = std::clamp(share_left, 0.0, 1.0);
  if (any_feed_forward_) gravity_torque(ff_model_, kin, g_in_trunk, s_left, data_);
  // Leg roles from the weight share: [left, right].
  ActuationRole leg_role[2] = {ActuationRole::double_support, ActuationRole::double_support};
  if (standing_) {
    leg_role[0] = leg_role[1] = ActuationRole::stand;
  } else if (s_left >= config_.single_support_share) {
    leg_role[0] = ActuationRole::stance;
    leg_role[1] = ActuationRole::swing;
  } else if (s_left <= 1.0 - config_.single_support_share) {
    leg_role[0] = ActuationRole::swing;
    leg_role[1] = ActuationRole::stance;
  }
  const bool current_mode = config_.mode == ActuationMode::goal_current;
  out.joint_count = static_cast<std::uint32_t>(dof_);
  out.use_goal_current = current_mode;
  for (std::size_t j = 0; j < dof_; ++j) {
    const JointActuation& cfg = config_.joints[j];
    const int leg = leg_of_joint_[j];
    const ActuationRole role = leg < 0 ? ActuationRole::stand : leg_role[leg];
    roles_[j] = role;
    double s = cfg.stiffness[static_cast<std::size_t>(role)];
    if (role == ActuationRole::stance)
      s += stance_blend_ * (cfg.stiffness[static_cast<std::size_t>(ActuationRole::stand)] - s);
    const double tau =
        any_feed_forward_ && cfg.feed_forward ? config_.gravity_scale * data_.tau_gravity_nm[j] : 0.0;
    tau_ff_nm_[j] = tau;
    out.stiffness[j] = s;
    if (current_mode) {
      out.q_goal_rad[j] = q_ref[j];
      // Without feed-forward the joint keeps the full budget (the stall current).
      out.goal_current_a[j] = cfg.feed_forward
                                  ? goal_current_a(servo_[j], tau, config_.goal_current_margin_nm)
                                  : servo_[j].stall_current_a;
    } else {
      out.q_goal_rad[j] =
          substituted_goal_rad(servo_[j], q_ref[j], tau, s, config_.limp_stiffness_below);
      out.goal_current_a[j] = 0.0;
    }
  }
}

}  // namespace capstep::control
