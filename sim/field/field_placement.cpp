#include "sim/field/field_placement.hpp"

#include <cmath>

namespace capstep::sim {

FieldPlacement place_field(const control::FieldPose& robot_in_world,
                           const control::FieldPose& start_in_field) noexcept {
  const double theta = control::wrap_angle(robot_in_world.theta_rad - start_in_field.theta_rad);
  const double c = std::cos(theta), s = std::sin(theta);
  return {robot_in_world.x_m - (c * start_in_field.x_m - s * start_in_field.y_m),
          robot_in_world.y_m - (s * start_in_field.x_m + c * start_in_field.y_m), theta};
}

control::FieldPose world_to_field(const FieldPlacement& p,
                                  const control::FieldPose& in_world) noexcept {
  const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
  const double dx = in_world.x_m - p.x_m, dy = in_world.y_m - p.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, control::wrap_angle(in_world.theta_rad - p.theta_rad)};
}

double magnetic_north_for(const FieldPlacement& placement, const control::CompassModel& compass,
                          double robot_declination_rad) noexcept {
  return control::wrap_angle(placement.theta_rad - compass.field_heading_rad +
                             compass.declination_rad - robot_declination_rad);
}

}  // namespace capstep::sim
