#pragma once
/// config/actuation.yaml: the compliant actuation's per-joint settings, resolved against a robot
/// model at load time (joint names live only in the YAML; the result is indexed in the model's
/// joint order). Per servo model: the nominal Position P Gain (addr 84) the stiffness scale
/// multiplies, the stall current, the stiffness scales of the roles and feed-forward on/off; per
/// joint by name: overrides of any of these. Plus the mode (goal substitution or goal current),
/// the gravity scale, the limp floor, the goal-current margin and the single-support share.
/// Loading is configure-time only (allocates, throws); every key is checked: unknown, missing,
/// wrong type or out of range are errors "<file>:<line>: <key>: <what>; <fix>", and nothing is
/// returned half-loaded.
#include <array>
#include <cstdint>
#include <string>

#include "control/model/robot_model.hpp"

namespace capstep::control {

/// How the feed-forward torque reaches the servos.
enum class ActuationMode : std::uint8_t {
  position_substitution,  ///< q_goal = q_ref + tau_ff / (s K_s) in position mode
  goal_current,           ///< q_goal = q_ref, Goal Current = (|tau_ff| + margin) / k_t (mode 5)
};

/// A joint's role in the current phase; indexes JointActuation::stiffness.
enum class ActuationRole : std::uint8_t {
  stand = 0,   ///< standing still, and arms and head always
  stance = 1,  ///< the leg carrying the weight alone (single support)
  swing = 2,   ///< a leg in the air
  double_support = 3,  ///< a leg sharing the weight with the other (the gait's double support)
};
inline constexpr std::size_t kActuationRoles = 4;

/// One joint's resolved settings.
struct JointActuation {
  double position_p_gain = 850.0;  ///< Position P Gain at stiffness 1 (control-table units)
  double stall_current_a = 5.2;    ///< one servo, at the configured supply voltage
  std::array<double, kActuationRoles> stiffness{1.0, 1.0, 1.0, 1.0};  ///< scale in [0, 1] per role
  bool feed_forward = true;
};

struct ActuationConfig {
  ActuationMode mode = ActuationMode::position_substitution;
  double gravity_scale = 1.0;           ///< multiplies the gravity torques, [0, 1.5]
  double limp_stiffness_below = 0.02;   ///< effective stiffness below this: limp, no substitution
  double goal_current_margin_nm = 0.5;  ///< added to |tau_ff| for the goal current, per joint
  /// share_left >= this: left leg stance, right leg swing; <= 1 - this: the opposite; in between
  /// both legs double_support. In (0.5, 1].
  double single_support_share = 0.9;
  /// [m] within this lateral distance of the support sole (mirrored CoM y below it, or beyond
  /// the sole towards the outside) the stance leg stiffens towards its stand scale, linearly to
  /// the full stand scale at the sole: a compliant stance leg swings as the pendulum on the
  /// orbit and still holds a CoM pushed back over its own foot. 0: off.
  double stance_stiff_within_m = 0.0;
  std::size_t dof = 0;
  std::array<JointActuation, kMaxDof> joints{};  ///< model joint order
};

/// Parses and validates config/actuation.yaml text against `model` (names resolved to joint
/// indices); `name` is used in error messages. Throws std::runtime_error.
ActuationConfig parse_actuation_config(const std::string& yaml_text, const std::string& name,
                                       const RobotModel& model);
/// The actuation that changes nothing: every joint at stiffness 1 in every role, no feed-forward,
/// position mode. The ActuatorCommand then carries the references as goals, as before compliance.
ActuationConfig neutral_actuation_config(const RobotModel& model);
/// Same from a file. Throws std::runtime_error (also when the file cannot be read).
ActuationConfig load_actuation_config(const std::string& path, const RobotModel& model);

}  // namespace capstep::control
