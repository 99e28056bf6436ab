#pragma once
/// Stepping on the spot: a phase oscillator in the spirit of Missura & Behnke's open-loop walk
/// (NimbRo DynamicGait) whose step time T and lateral step size are set by the capture-step
/// controller every cycle.
///
/// One step is one unit of phase s in [0, 1); at s = 1 the swing foot touches down and the support
/// exchanges (the gait's support sign l flips, s restarts at 0). The phase rate is
///   ds/dt = (1 - s) / T,  limited to [1 / max_step_time, 1 / min_step_time],
/// so the touchdown lands T seconds from now (a T shorter than one cycle finishes the step this
/// cycle; a long T, e.g. while the CoM crosses the support foot, slows the swing down, but no step
/// lasts longer than max_step_time: with both feet nearly down the CoM no longer moves like a
/// point-foot LIP and may never reach delta, so a T that never shrinks must not freeze the gait).
/// Within a step, with b(s) = (1 - cos(pi s)) / 2 and lateral positions in the trunk frame:
///   support foot   y_s(s) = y_s0 + (-l w/2 - y_s0) b(s) + l A sin(pi s)    (trunk sways over it)
///   swing foot     y_w(s) = y_s(s) + S0 + (S - S0) b(s),   z_w = -h + H sin(pi u(s))
///   u(s) = max(0, s - a) / (1 - a), a = lift_start_phase (double support before the lift)
///   support foot   z_s    = -h                              (the support leg is never shortened)
/// w hip width, A sway amplitude, H step height, h leg height, S0 the swing foot's offset from the
/// support foot at lift-off, S the commanded step size. Both feet stay flat and straight ahead.
/// The sway shifts the trunk, and with it the CoM, over the stance foot: stepping in place without
/// that lateral weight shift is marginal (the CoM sits at the inner edge of the stance foot).
/// update() is noexcept and allocation-free.
#include <array>
#include <cstdint>
#include <string>

#include "control/gait/leg_ik.hpp"

namespace capstep::control {

/// How the trunk moves over the stance foot within a step (gait.sway_profile).
enum class SwayProfile : std::uint8_t {
  /// y_s = y_s0 + (-l w/2 - y_s0) b(s) + l A sin(pi s): a fixed kinematic sway of amplitude A.
  sine,
  /// The trunk follows the linear inverted pendulum about the stance foot between the exchanges:
  /// its distance from the support foot is d(s) = (d0 sinh(k (1 - s)) + d1 sinh(k s)) / sinh(k),
  /// k = omega T_n, d0 where the step began, d1 = S / 2 (midway to the commanded touchdown). This
  /// is the one motion with the pivot (the ZMP) fixed under the stance ankle, so a compliant ankle
  /// carries no torque on the nominal orbit and the body swings as the controller's pendulum.
  lip,
};

/// What the support leg does between the lift and the touchdown (gait.single_support).
enum class SingleSupport : std::uint8_t {
  sway,  ///< it follows the sway profile: the trunk is moved over the stance foot all step long
  /// it holds the posture it had at the lift (lift_start_phase): the body above the stance ankle
  /// swings as one rigid pendulum, and the sway moves the trunk only while both feet are down.
  /// With a compliant stance ankle this is the pendulum the capture step is computed for; a
  /// posture the phase moves is a torque the phase applies (docs/capture_steps.md).
  hold,
};

/// config/balance.yaml, section `gait`.
struct SteppingGaitParams {
  double hip_width = 0.11;        ///< [m] lateral distance between the hip frames
  double leg_height = 0.50;       ///< [m] hip-to-sole height while stepping (knees slightly bent)
  double step_height = 0.035;     ///< [m] swing foot lift at mid-step
  double sway_amplitude = 0.015;  ///< [m] lateral trunk shift toward the stance foot at mid-step
  double min_step_time = 0.15;    ///< [s] fastest step the legs can swing (phase-rate limit)
  double max_step_time = 0.8;     ///< [s] slowest step (lower phase-rate limit)
  double touchdown_hysteresis = 0.005;  ///< [m] early touchdown: swing sole this far below support
  double early_touchdown_phase = 0.6;   ///< phase after which a measured touchdown ends the step
  /// Phase at which the swing foot leaves the ground: [0, lift_start_phase) is double support,
  /// during which the sway moves the weight onto the stance foot before the other foot lifts.
  double lift_start_phase = 0.0;
  /// Sagittal foot placement (see BalanceStage): the swing foot lands sagittal_gain times the
  /// sagittal capture point offset from the support foot, at most sagittal_max_step. 0 disables.
  double sagittal_gain = 0.0;
  double sagittal_max_step = 0.0;  ///< [m]
  /// Stepping on the spot: the sagittal step also pulls the CoM back to where the robot started
  /// stepping (leg odometry, sagittal_odometry()) by this fraction of its distance. 0 disables.
  double sagittal_position_gain = 0.0;
  /// [rad] Commanded trunk roll toward the stance leg at mid-step (0 at nominal exchanges; after an
  /// early touchdown the lean left over blends out over the new step as b(s) rises). In single
  /// support the stance hip roll servo saturates and the trunk drops toward the swing side; the
  /// lean commands against that drop. The feet stay level and where the gait puts them; only the
  /// trunk turns about the hip centre (docs/capture_steps.md, "Trunk lean").
  double trunk_lean = 0.0;
  SwayProfile sway_profile = SwayProfile::sine;
  SingleSupport single_support = SingleSupport::sway;
  /// [s] time constant of a first-order lag between the controller's T and the phase rate
  /// (1 - s) / T; 0: none, the touchdown lands T from now. Where the gait's phase carries the CoM
  /// (stiff joints, the lip sway), an immediate rate closes a positive loop with the timing: a CoM
  /// ahead of the orbit shortens T, the faster phase moves the trunk faster, and the CoM gets
  /// further ahead (docs/capture_steps.md, "The pendulum robot").
  double step_rate_filter_s = 0.0;
  /// [1/s], [s] the pendulum of the lip profile: omega and the nominal step time T_n (the
  /// model's omega sqrt(g/h), not the identified one, and open_loop_step_time, copied in by the
  /// balance config loader).
  double lip_omega = 3.96;
  double lip_step_time = 0.43;
};

/// Empty if usable, else a message naming the field.
std::string validate(const SteppingGaitParams& p);

/// What the controller sets each cycle.
struct GaitCommand {
  double T = 0.3;           ///< [s] time until the support exchange
  double step_size = 0.11;  ///< [m] signed lateral position of the swing foot's touchdown relative
                            ///< to the support foot, support frame (+y left)
  /// [m] sagittal position of the swing foot's touchdown relative to the support foot (+x
  /// forward), clamped to +-sagittal_max_step by the gait.
  double sagittal_step = 0.0;
  /// SingleSupport::hold applies (false: this step sways as SingleSupport::sway). The start-up
  /// steps launch the oscillation with every joint stiff, so there the sway must carry the CoM.
  bool hold_single_support = true;
  /// Walking (0 on the spot): the sagittal stride [m] the swing foot lands ahead of the support
  /// foot on top of sagittal_step (the support foot goes from where it landed to stride / 2
  /// behind the hip over the step), and the turn [rad, +z left] of this step (the swing foot
  /// lands turn / 2 yawed against the trunk, the support foot turns to -turn / 2 under it).
  double stride = 0.0;
  double turn = 0.0;
};

/// A planar pose of the walking robot in the odometry frame (where it stood at reset(): x
/// forward, y left, yaw about +z) [m], [rad].
struct Pose2d {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

class SteppingGait {
 public:
  explicit SteppingGait(const SteppingGaitParams& params);

  /// Standing on both feet under the hips, about to lift the foot opposite to `support_sign`.
  void reset(int support_sign) noexcept;

  /// Advances by dt [s] under `cmd`. `swing_sole_height` is the measured height of the swing sole
  /// above the support sole [m] (NaN when not measured): below -touchdown_hysteresis after
  /// early_touchdown_phase it ends the step early (the foot met the ground); the foot then becomes
  /// the support where it was last commanded (no lateral jump; its leg extends to leg_height over
  /// the next cycle). Returns true if the support exchanged this cycle.
  bool update(double dt, const GaitCommand& cmd, double swing_sole_height) noexcept;

  /// Sole target of a leg in its hip frame.
  const FootTarget& foot(GaitLeg leg) const noexcept {
    return feet_[static_cast<std::size_t>(leg)];
  }
  int support_sign() const noexcept { return support_sign_; }  ///< +1 right, -1 left support
  GaitLeg support_leg() const noexcept {
    return support_sign_ > 0 ? GaitLeg::right : GaitLeg::left;
  }
  double phase() const noexcept { return phase_; }  ///< s in [0, 1)
  double time_in_step() const noexcept { return time_in_step_; }
  /// [m] sagittal position of the support foot relative to where it stood at reset(), summed over
  /// the commanded touchdowns (leg odometry, +x forward).
  double sagittal_odometry() const noexcept { return x_odometry_; }
  /// Leg odometry: the robot's pose (midway between the soles, their mean yaw) in the frame it
  /// stood in at reset(), from the commanded touchdowns; updated at each support exchange.
  const Pose2d& odometry() const noexcept { return odometry_; }
  /// Counts the reset()s: a reader that sees it change knows odometry() restarted from zero.
  std::uint32_t odometry_epoch() const noexcept { return odometry_epoch_; }
  /// [m] the strides planned since reset() (the spot the sagittal pull-back aims at moves with
  /// them).
  double planned_stride_sum() const noexcept { return stride_sum_; }
  const SteppingGaitParams& params() const noexcept { return params_; }
  /// Replaces the parameters (validated by the caller: validate(params) empty); the gait uses them
  /// from its next update on, mid-step included (live tuning). Loop function.
  void set_params(const SteppingGaitParams& params) noexcept { params_ = params; }

 private:
  void exchange() noexcept;
  void write_feet() noexcept;

  SteppingGaitParams params_;
  int support_sign_ = 1;
  double phase_ = 0.0;
  double time_in_step_ = 0.0;
  double y_support0_ = 0.0;  // support foot lateral position in the trunk frame at step start
  double offset0_ = 0.0;     // swing foot minus support foot at step start
  double step_size_ = 0.0;   // latest commanded step size
  double y_support_ = 0.0, y_swing_ = 0.0, z_swing_ = 0.0;
  double y_support_held_ = 0.0;  // SingleSupport::hold: the support foot's y at the lift
  bool support_held_ = false;
  bool hold_allowed_ = true;     // GaitCommand::hold_single_support of the latest update
  // Sagittal: the support foot returns under its hip over the step (the trunk moves over it),
  // the swing foot blends from where it was to sagittal_step ahead of the support foot.
  double x_support0_ = 0.0, x_offset0_ = 0.0, x_step_ = 0.0;
  double phi_ = 0.0, phi0_ = 0.0;  // trunk lean now and at the start of the step [rad]
  double rate_ = -1.0;             // filtered phase rate [1/s]; < 0: not yet set
  double x_support_ = 0.0, x_swing_ = 0.0;
  double x_odometry_ = 0.0;
  double stride_ = 0.0, stride_sum_ = 0.0;  // latest commanded stride, strides since reset [m]
  double turn_ = 0.0;                       // latest commanded turn [rad]
  double yaw_support_ = 0.0, yaw_swing_ = 0.0;    // sole yaw in the trunk frame [rad]
  double yaw_support0_ = 0.0, yaw_swing0_ = 0.0;  // the same at the step's start
  Pose2d support_in_odom_{};  // the support sole's pose in the odometry frame
  Pose2d odometry_{};
  std::uint32_t odometry_epoch_ = 0;
  std::array<FootTarget, 2> feet_{};
};

}  // namespace capstep::control
