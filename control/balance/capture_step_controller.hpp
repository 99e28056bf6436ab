#pragma once
/// Lateral capture-step controller (T, F) = B(y, ydot) of Missura et al., RoboCup 2013
/// ("Learning to Improve Capture Steps", section "Lateral Gait Control"; capture-steps notes 3-6).
///
/// Frame: the support-foot frame, +y to the robot's left. Support sign l = +1 on right support
/// (the CoM is then at y > 0), l = -1 on left support. Everything is computed in the mirrored
/// (right-support) frame ym = l y, ydm = l ydot and mirrored back, so B(-y, -ydot; -l) = -B(y,
/// ydot; l).
///
/// Control laws (paper):
///  1. timing: T is the time until the CoM reaches the support exchange location delta,
///     T = later root of y(T) = delta  (lip_time_to_location);
///  2. step size: the new foot is placed so that the CoM passes the next apex at alpha,
///     F = l sqrt(ydot'^2/omega^2 + alpha^2), (y', ydot') = the state forwarded by T;
///     F is the lateral offset from the CoM at exchange to the new foot. The step size handed to
///     the gait is the new foot's lateral position relative to the current support foot, S = y' +
///     F.
/// States the formulas do not cover (notes section 4), in the mirrored frame, checked in order:
///  - invalid: non-finite input                      -> T = crossing_wait_time, nominal step;
///  - crossing: ym <= 0 (CoM on/over the support foot) or E > 0 moving inward (ydm < 0, it will
///  cross
///    the pivot) -> no step helps (it would be a cross-over): T = crossing_wait_time, nominal step;
///  - overdue: ym >= delta moving outward: the exchange location is behind us -> T = 0, step now;
///  - stalling: E < E(delta, 0): the CoM turns back before delta -> T = time to apex, step at the
///  apex;
///  - nominal: T = later root as above.
/// T is clamped to [0, max_step_time]; S to [min_step_size, max_step_size] (reported).
///
/// Bounded ZMP offset (option, zmp_limit > 0; the later capture-step model, notes 5.1, off in the
/// paper's): the flat stance foot can hold the CoM's pivot anywhere under the sole, so before T
/// the controller picks the constant ZMP offset z that brings the CoM to delta at the nominal
/// time (2 tau after the last exchange), clamped to +-zmp_limit; over the last kZmpMinHorizon
/// before that time z fades to 0, and past it the controller is the point foot's.
/// Timing, the stalling/crossing tests and the exchange state c' are then computed about z: a
/// disturbance the foot can absorb leaves the step nominal, and only what exceeds the bound
/// changes T and F.
/// All per-cycle functions are noexcept and allocation-free.
#include <cstdint>
#include <string>

#include "control/balance/lip.hpp"

namespace capstep::control {

/// The paper's four controllers of increasing complexity.
enum class BalanceMode : std::uint8_t {
  open_loop,            ///< fixed step time and step size, no feedback ("No Feedback")
  timing,               ///< T from the LIP, nominal step size
  timing_step,          ///< T and F from the LIP
  timing_step_learning  ///< T and F from the LIP, F minus the learned correction f
};

/// Name used in config files and summaries: "open_loop", "timing", ...
const char* to_string(BalanceMode mode) noexcept;
/// Parses a name from to_string; false if unknown.
bool parse_balance_mode(const std::string& name, BalanceMode& mode) noexcept;

/// Immutable controller parameters (config/balance.yaml, section `controller`).
struct CaptureStepParams {
  /// [1/s] the pendulum the controller computes with: sqrt(identified_c) when the lateral dynamics
  /// were identified on the robot (capstep identify), else omega_gravity.
  double omega = 4.0;
  double omega_gravity = 4.0;  ///< sqrt(g/h) [1/s], h the CoM height from the model
  /// [1/s^2] C of the fitted single-support dynamics ydd = C (y - p); 0: not identified.
  double identified_c = 0.0;
  /// [m] p of that fit, mirrored (from the support sole towards the swing side; < 0 outside the
  /// support foot): the controller's pendulum pivots there. alpha, delta and the step sizes stay
  /// measured from the soles; the controller works about the pivots (about_pivot()). 0: the sole.
  double identified_pivot = 0.0;
  double alpha = 0.04;                ///< nominal apex distance [m]
  double delta = 0.055;               ///< support exchange location [m], delta > alpha
  double open_loop_step_time = 0.33;  ///< [s] step duration of the open-loop gait (1 / step rate)
  double nominal_step_size = 0.11;    ///< [m] foot-to-foot lateral distance without step feedback
  double crossing_wait_time = 0.33;   ///< [s] T reported while the CoM crosses the support foot
  double max_step_time = 1.0;         ///< [s] upper bound on T
  double min_step_size = 0.08;        ///< [m] minimal lateral foot distance (feet must not collide)
  double max_step_size = 0.30;        ///< [m] largest reachable lateral foot distance
  double zmp_limit = 0.0;             ///< [m] bound on the lateral ZMP offset; 0: point foot
};

/// Shortest horizon [s] over which the ZMP offset is computed, and the time over which it fades
/// to 0 before the nominal time: the offset's denominator goes as (omega t)^2.
inline constexpr double kZmpMinHorizon = 0.05;

/// Empty if the parameters are usable, else a message naming the field and the fix.
std::string validate(const CaptureStepParams& p);

/// Nominal half step time tau = arccosh(delta/alpha)/omega [s] (apex -> delta); a nominal step is 2
/// tau.
double nominal_half_step_time(const CaptureStepParams& p) noexcept;

/// The same controller about its pivots: alpha, delta measured from the pivot, and the step
/// sizes pivot to pivot (S - 2 p), identified_pivot 0. Identity when the pivot is the sole.
CaptureStepParams about_pivot(const CaptureStepParams& p) noexcept;

/// Which branch of the controller produced the command.
enum class CaptureStepCase : std::uint8_t {
  nominal,
  overdue,
  stalling,
  crossing,
  invalid,
  open_loop
};
const char* to_string(CaptureStepCase c) noexcept;

/// One controller evaluation, in the support-foot frame unless named mirrored.
struct CaptureStepInput {
  double y = 0.0;                   ///< CoM lateral position in the support frame [m]
  double ydot = 0.0;                ///< CoM lateral velocity in the support frame [m/s]
  int support_sign = 1;             ///< +1 right support, -1 left support
  double time_in_step = 0.0;        ///< [s] since the last support exchange (open_loop, ZMP)
  double learned_correction = 0.0;  ///< f(ym, ydm) [m], subtracted in timing_step_learning only
};

struct StepCommand {
  double T = 0.0;          ///< [s] time until the support exchange, >= 0
  double F = 0.0;          ///< [m] signed offset from the CoM at exchange to the new foot
  double step_size = 0.0;  ///< [m] signed lateral position of the new foot rel. to the support foot
  double F_model = 0.0;    ///< [m] mirrored model F before learning and clamping (for logs)
  LipState at_exchange;    ///< predicted CoM state at the exchange, support frame
  double zmp = 0.0;        ///< [m] lateral ZMP offset the prediction assumes, support frame
  CaptureStepCase status = CaptureStepCase::nominal;
  bool clamped = false;  ///< step_size was limited to [min_step_size, max_step_size]
};

/// (T, F) = B(y, ydot) - (0, f) for the selected mode. Pure function of its inputs.
StepCommand compute_capture_step(const CaptureStepParams& p, BalanceMode mode,
                                 const CaptureStepInput& in) noexcept;

}  // namespace capstep::control
