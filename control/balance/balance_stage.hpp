#pragma once
/// One balance cycle for the robot process: capture-step controller + step learner + stepping gait
/// + leg IK. Input: the CoM state in the support-foot frame (from kinematics) and the time;
/// output: leg joint targets and what the controller decided (for logs and figures).
///
///   l = support sign; (ym, ydm) = l (y, ydot)
///   learning mode: learner.record(ym, ydm); f = learner.correction(ym, ydm)
///   (T, F) = B(y, ydot) - (0, f)              compute_capture_step
///   gait.update(dt, T, step size)             phase, feet in the hip frames, support exchange
///   learning mode, on exchange: learner.support_exchanged()
///   q = IK(feet)                              written at the model's leg joint indices
/// The CoM state must be expressed in the frame of the foot support_sign() named BEFORE the call;
/// when update() reports an exchange, the next call's state is in the new support foot's frame.
/// After (re)start the first `startup_open_loop_steps` steps run open-loop to build the sway.
/// update() is noexcept and allocation-free; construction sizes everything.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "control/balance/balance_config.hpp"
#include "control/balance/capture_step_controller.hpp"
#include "control/balance/step_learner.hpp"
#include "control/gait/leg_ik.hpp"
#include "control/gait/stepping_gait.hpp"

namespace capstep::control {

struct BalanceInput {
  double time = 0.0;                 ///< [s] monotonic time of the sample (sim or robot clock)
  double com_y_in_support = 0.0;     ///< [m] lateral CoM position, support-foot frame (+y left)
  double com_ydot_in_support = 0.0;  ///< [m/s]
  double swing_sole_height = std::numeric_limits<double>::quiet_NaN();  ///< [m], NaN: unknown
  /// [m], [m/s] sagittal CoM position (+x forward) in the support-foot frame relative to where it
  /// stands in the standing pose, and its velocity: the sagittal foot placement's input.
  double com_x_in_support = 0.0;
  double com_xdot_in_support = 0.0;
};

struct BalanceOutput {
  StepCommand command;  ///< T, F, step size, case, clamping (before the gait ran)
  BalanceMode mode_used = BalanceMode::open_loop;  ///< open_loop during start-up steps
  double learned_correction = 0.0;  ///< [m] f(ym, ydm) subtracted from the step (learning mode)
  int support_sign = 1;             ///< after this cycle: +1 right, -1 left support
  double phase = 0.0;               ///< gait phase after this cycle
  bool exchanged = false;           ///< the support exchanged in this cycle
  bool ik_ok = true;                ///< both legs' IK targets were reachable
  std::uint64_t steps = 0;          ///< support exchanges since reset
};

class BalanceStage {
 public:
  /// leg_joints[leg][k]: index in q_target of leg joint k (model order: hip yaw, hip roll, hip
  /// pitch, knee, ankle pitch, ankle roll), e.g. RobotModel::leg_joints(Foot). `ik` must outlive
  /// the stage. Throws std::invalid_argument on bad parameters.
  BalanceStage(const BalanceConfig& config, const LegIk& ik,
               const std::array<std::array<int, 6>, 2>& leg_joints);

  /// (Re)start from standing, `support_sign` the first support foot. Pending learner states are
  /// dropped (never learn across a reset); the learned table is kept.
  void reset(double time, int support_sign) noexcept;

  /// One cycle; writes the 12 leg targets into q_target[0..q_size) (other joints untouched).
  const BalanceOutput& update(const BalanceInput& in, double* q_target,
                              std::size_t q_size) noexcept;

  void set_mode(BalanceMode mode) noexcept { config_.mode = mode; }
  /// The walking velocity to reach (clamped to config().walk; reached at its accelerations). A
  /// zero velocity is stepping on the spot. Safe in the loop.
  void set_walk_velocity(const WalkVelocity& v) noexcept {
    walk_target_ = clamp_to_limits(config_.walk, v);
  }
  /// The velocity the gait walks with now (the ramped command).
  const WalkVelocity& walk_velocity() const noexcept { return walk_now_; }
  /// Live tuning: the controller's, the learner's (its grid unchanged) and the gait's parameters,
  /// validated by the caller (parse_balance_config), used from the next update on. Loop function.
  void set_params(const CaptureStepParams& controller, const StepLearnerParams& learner,
                  const SteppingGaitParams& gait) noexcept {
    config_.controller = controller;
    config_.learner = learner;
    config_.gait = gait;
    learner_.set_params(learner, controller.alpha);
    gait_.set_params(gait);
  }
  BalanceMode mode() const noexcept { return config_.mode; }
  int support_sign() const noexcept { return gait_.support_sign(); }
  const BalanceOutput& output() const noexcept { return out_; }
  StepLearner& learner() noexcept { return learner_; }
  const StepLearner& learner() const noexcept { return learner_; }
  const SteppingGait& gait() const noexcept { return gait_; }
  const BalanceConfig& config() const noexcept { return config_; }

 private:
  BalanceConfig config_;
  const LegIk& ik_;
  std::array<std::array<int, 6>, 2> leg_joints_;
  StepLearner learner_;
  SteppingGait gait_;
  BalanceOutput out_;
  WalkVelocity walk_target_{}, walk_now_{};
  double last_time_ = 0.0;
  bool have_time_ = false;
  std::uint64_t steps_since_reset_ = 0;
  // Orbital energy of the current step's samples (time, E), for the learner's disturbance test.
  static constexpr std::size_t kEnergyHistory = 256;
  std::array<double, kEnergyHistory> energy_t_{}, energy_e_{};
  std::size_t energy_count_ = 0;
  void watch_disturbance(double time, double ym, double ydm) noexcept;
};

}  // namespace capstep::control
