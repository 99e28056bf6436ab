#include "control/localization/field_heading.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace capstep::control {

void FieldHeadingCalibration::add(double heading_rad) noexcept {
  sum_cos_ += std::cos(heading_rad);
  sum_sin_ += std::sin(heading_rad);
  ++n_;
}

double FieldHeadingCalibration::field_heading_rad(double facing_in_field_rad) const noexcept {
  return std::remainder(std::atan2(sum_sin_, sum_cos_) - facing_in_field_rad,
                        2.0 * std::numbers::pi);
}

double FieldHeadingCalibration::spread_rad() const noexcept {
  if (n_ == 0) return std::numeric_limits<double>::infinity();
  const double r = std::hypot(sum_cos_, sum_sin_) / static_cast<double>(n_);
  return r <= 0.0 ? std::numeric_limits<double>::infinity() : std::sqrt(-2.0 * std::log(r));
}

}  // namespace capstep::control
