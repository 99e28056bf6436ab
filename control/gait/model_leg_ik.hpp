#pragma once
/// The gait's LegIk on the robot model, chosen per robot at configure time: the analytic IK
/// (control/kinematics/leg_ik.hpp) when both legs have its structure (hip axes meeting in one
/// point, ankle axes too, the sole straight below), otherwise the numerical damped-least-squares
/// IK (control/kinematics/leg_ik_numeric.hpp), warm-started from the leg's previous answer.
#include <array>
#include <string>

#include "control/gait/leg_ik.hpp"
#include "control/kinematics/leg_chain.hpp"
#include "control/kinematics/leg_ik.hpp"
#include "control/kinematics/leg_ik_numeric.hpp"
#include "control/model/robot_model.hpp"

namespace capstep::control {

enum class LegIkSolver : std::uint8_t { analytic, numeric };

class ModelLegIk final : public LegIk {
 public:
  /// Picks the solver from the model (never throws on a loaded model). The numerical solver's
  /// warm start begins at the model's standing pose.
  explicit ModelLegIk(const RobotModel& model);

  /// Sole pose in the hip frame -> angles, clamped to reach and joint limits (false if clamped).
  /// The numerical solver starts from this leg's previous answer (a cache: the loop thread owns
  /// it, as it owns the stage that calls this).
  bool solve(GaitLeg leg, const FootTarget& target, LegAngles& q) const noexcept override;

  /// The full result of the last solve of `leg` (iterations, reach error).
  const LegIkResult& last_result(GaitLeg leg) const noexcept {
    return last_[static_cast<std::size_t>(leg)];
  }

  LegIkSolver solver() const noexcept { return solver_; }
  /// Why the analytic solver does not apply (empty when it does).
  const std::string& analytic_refusal() const noexcept { return refusal_; }
  /// The leg as a chain (hip_in_trunk: the hip frame's origin; q_index: the leg's joints).
  const LegChain& leg(GaitLeg leg) const noexcept { return chains_[static_cast<std::size_t>(leg)]; }
  /// Lateral distance between the two hip frames [m] (the gait's hip_width).
  double hip_width() const noexcept;
  /// Leg joint indices in q order, [left, right], for BalanceStage.
  std::array<std::array<int, 6>, 2> leg_joints() const noexcept;

 private:
  std::array<LegChain, 2> chains_;
  std::array<LegIkModel, 2> analytic_{};
  LegIkSolver solver_ = LegIkSolver::analytic;
  std::string refusal_;
  LegIkNumericParams params_;
  mutable std::array<LegAngles, 2> warm_{};
  mutable std::array<LegIkResult, 2> last_{};
};

}  // namespace capstep::control
