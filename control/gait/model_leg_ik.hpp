#pragma once
/// The gait's LegIk on the robot model: both legs' analytic IK (control/kinematics/leg_ik.hpp),
/// built from the URDF at configure time.
#include <array>

#include "control/gait/leg_ik.hpp"
#include "control/kinematics/leg_ik.hpp"
#include "control/model/robot_model.hpp"

namespace capstep::control {

class ModelLegIk final : public LegIk {
 public:
  /// Throws std::runtime_error (from make_leg_ik_model) if a leg does not fit the analytic IK.
  explicit ModelLegIk(const RobotModel& model);

  /// Sole pose in the hip frame -> angles, clamped to reach and URDF limits (false if clamped).
  bool solve(GaitLeg leg, const FootTarget& target, LegAngles& q) const noexcept override;

  const LegIkModel& leg(GaitLeg leg) const noexcept { return legs_[static_cast<std::size_t>(leg)]; }
  /// Lateral distance between the two hip centres [m] (the gait's hip_width).
  double hip_width() const noexcept;
  /// Leg joint indices in q order, [left, right], for BalanceStage.
  std::array<std::array<int, 6>, 2> leg_joints() const noexcept;

 private:
  std::array<LegIkModel, 2> legs_;
};

}  // namespace capstep::control
