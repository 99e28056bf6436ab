#pragma once
/// The one mapping between the compass reading and the robot's heading on the field.
///
/// The reading is the trunk's heading the attitude estimator fuses from the magnetometer
/// (control/estimation/attitude_estimator.hpp: the yaw of R_world_trunk, world x true north,
/// counterclockwise). The field's +x axis has the calibrated heading field_heading
/// (`capstep field-heading`, config/localization.yaml `compass.field_heading_deg`), and
/// `declination` is added to a reading the estimator did not correct. A robot facing theta in the
/// field then reads
///   heading = theta + field_heading - declination,
/// and a reading maps back to theta = heading - field_heading + declination, both wrapped into
/// [-pi, pi]. Loop-safe: noexcept, allocation-free.
#include "control/localization/localization_config.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::control {

/// The reading a robot facing `theta_in_field_rad` gives (rad, world frame).
inline double expected_compass_heading(const CompassModel& m, double theta_in_field_rad) noexcept {
  return wrap_angle(theta_in_field_rad + m.field_heading_rad - m.declination_rad);
}

/// The robot's heading in the field (rad) from a reading `heading_rad` (world frame).
inline double field_theta_from_compass(const CompassModel& m, double heading_rad) noexcept {
  return wrap_angle(heading_rad - m.field_heading_rad + m.declination_rad);
}

}  // namespace capstep::control
