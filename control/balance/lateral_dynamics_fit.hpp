#pragma once
/// Does the robot's lateral CoM move like the controller's pendulum? Fits
///   ydd = k (y - c)
/// by least squares to the mirrored lateral CoM state (y, ydot) of single support, ydd from the
/// change of ydot between samples. A linear inverted pendulum about the sole gives k = +omega^2 and
/// c = 0 (the CoM falls away from the foot); k < 0 means the CoM is held and driven (the flat foot
/// and the position-controlled joints move it along the gait's sway, like a spring) and the
/// capture-step model does not describe it. `capstep identify` prints the fit beside alpha and
/// delta. Samples within `guard` samples of a support exchange are left out (the velocity jumps
/// with the frame, and a low-passed velocity carries the jump for a few time constants; identify
/// uses three). Offline use; observe() is allocation-free.
#include <array>
#include <cstddef>
#include <cstdint>

namespace capstep::control {

/// The least R^2 at which the fitted C is trusted to replace g/h (`capstep identify` writes 0
/// below it): a line that explains less of ydd has a slope the noise sets, not the robot.
inline constexpr double kPendulumFitMinR2 = 0.8;

struct LateralDynamics {
  std::uint64_t samples = 0;
  double k_1_s2 = 0.0;    ///< [1/s^2] ydd per metre of y
  double centre_m = 0.0;  ///< [m] c, where ydd = 0
  double r2 = 0.0;        ///< fraction of the variance of ydd the line explains
};

class LateralDynamicsFit {
 public:
  static constexpr std::size_t kMaxGuard = 512;  ///< samples; larger guards are clamped
  explicit LateralDynamicsFit(std::size_t guard = 10) noexcept;

  /// One cycle's mirrored state (support frame) at time t [s]. `single_support` false (both feet
  /// down, the gait's lift_start_phase): the sample only carries the velocity difference to the
  /// next one and is not fitted; two loaded legs are not the pendulum of one.
  void observe(double ym, double ydm, double t, bool single_support = true) noexcept;
  /// The support exchanged after the last observe(): the step's last `guard` samples are dropped.
  void support_exchanged() noexcept;

  /// The fit over the samples kept so far; samples = 0 when fewer than 3 or y never varied.
  LateralDynamics result() const noexcept;

 private:
  struct Sums {
    double n = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
    void add(double xi, double yi, double w) noexcept;
  };
  std::size_t guard_;
  Sums kept_;           // samples of finished steps, and of this step older than the guard
  std::array<double, 2 * kMaxGuard> pending_{};  // (y, ydd) of this step's newest samples
  std::size_t pending_n_ = 0, pending_head_ = 0;
  std::size_t in_step_ = 0;  // samples since the exchange
  bool have_prev_ = false;
  double prev_y_ = 0.0, prev_ydot_ = 0.0, prev_t_ = 0.0;
  bool prev_single_ = true;
};

}  // namespace capstep::control
