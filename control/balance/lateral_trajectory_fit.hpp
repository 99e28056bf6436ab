#pragma once
/// Does the robot's lateral CoM move like the controller's pendulum, judged by whole steps?
/// Fits ydd = C (y - p) to the mirrored lateral CoM position of each single-support segment in
/// its integrated form
///   y(t) = y0 + v0 t + C * I2(t) - C p t^2 / 2,   I2(t) = integral_0^t integral_0^s y du ds,
/// with the segment's own initial state (y0, v0) free and C, p shared by all segments
/// (least squares, linear in (C, C p) once each segment's y0 + v0 t is projected out).
/// Unlike a per-sample second difference (LateralDynamicsFit), which turns a 7 Hz ripple of
/// 0.5 mm into 1 m/s^2 of "acceleration" and cannot reach a high R^2 on any real robot, this
/// fit integrates: a ripple of zero mean over a step hardly moves I2. R^2 is the fraction of the
/// segments' deviation from uniform motion (the residual after y0 + v0 t) the pendulum explains.
/// Uses positions only, so the velocity filter's lag at an exchange does not enter.
/// Offline use (`capstep identify`); observe() is allocation-free (the segment buffer is sized
/// at construction; samples beyond it are counted and dropped).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace capstep::control {

struct LateralTrajectory {
  std::uint64_t samples = 0;   ///< fitted samples
  std::uint64_t segments = 0;  ///< fitted single-support segments
  double c_1_s2 = 0.0;         ///< [1/s^2] C: ydd per metre of (y - p)
  double pivot_m = 0.0;        ///< [m] p, where ydd = 0 (mirrored support frame)
  double r2 = 0.0;             ///< of the deviation from uniform motion
  double rms_residual_m = 0.0;
};

class LateralTrajectoryFit {
 public:
  /// guard: samples left out at either end of a segment (the touchdown's impact);
  /// max_segment: the longest segment kept, in samples.
  explicit LateralTrajectoryFit(std::size_t guard = 20, std::size_t max_segment = 4096);

  /// One cycle's mirrored lateral CoM position ym [m] at time t [s]. single_support false ends
  /// the current segment (two loaded legs are not the pendulum of one).
  void observe(double ym, double t, bool single_support = true) noexcept;
  /// The support exchanged after the last observe(): the segment ends.
  void support_exchanged() noexcept;

  LateralTrajectory result() const noexcept;
  std::uint64_t dropped_samples() const noexcept { return dropped_; }

 private:
  void close_segment() noexcept;

  std::size_t guard_;
  std::vector<double> t_, y_;  // this segment, preallocated
  std::size_t n_ = 0;
  std::uint64_t dropped_ = 0;
  // Normal equations over all segments of b = A [C, C p]^T, A = [I2, -t^2/2] after projection.
  double aa_ = 0, ab_ = 0, bb_ = 0, ay_ = 0, by_ = 0, yy_ = 0;
  std::uint64_t samples_ = 0, segments_ = 0;
};

}  // namespace capstep::control
