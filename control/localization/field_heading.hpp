#pragma once
/// Calibrating the field's direction for the compass observation: with the robot standing on the
/// field facing a known direction (`facing_in_field_rad`, 0 = towards the opponent goal), the
/// heading the attitude estimator reports (world frame, control/frames.hpp) is averaged; the
/// field's heading is then mean - facing, the value config/localization.yaml
/// `compass.field_heading_deg` takes. Measured with the same compass and declination the filter
/// will read, so both cancel. The mean is circular (atan2 of the mean sine and cosine) and the
/// spread is the circular standard deviation sqrt(-2 ln R), R the mean resultant length.
/// add() is allocation-free.
#include <cstdint>

namespace capstep::control {

class FieldHeadingCalibration {
 public:
  /// One heading reading (rad).
  void add(double heading_rad) noexcept;
  std::uint64_t samples() const noexcept { return n_; }
  /// The field's heading for a robot facing `facing_in_field_rad` while measuring, in (-pi, pi].
  double field_heading_rad(double facing_in_field_rad) const noexcept;
  /// Circular standard deviation of the readings (rad); infinity before any reading.
  double spread_rad() const noexcept;

 private:
  double sum_cos_ = 0.0, sum_sin_ = 0.0;
  std::uint64_t n_ = 0;
};

}  // namespace capstep::control
