#pragma once
/// Where the soccer field lies in the simulation's world, so the simulated robot stands at the
/// configured start pose (config/localization_run.yaml) and its compass agrees with the field's
/// calibrated heading (config/localization.yaml `compass`).
///
/// The placement X_world_field (planar: origin (x, y) and the +x axis's angle theta in the world)
/// puts a robot standing at r_world at s_field: theta = r.yaw - s.theta, origin = r - R(theta) s.
///
/// The compass: with simulated magnetic north at angle n from world +x (sim.yaml
/// `magnetometer.north_heading_deg`), the attitude estimator of a robot at world yaw psi reads
///   h = psi - n - d_robot                     (d_robot: config/robot.yaml
///   `compass.declination_deg`)
/// and the localization expects h = theta_field + field_heading - d_loc (compass_heading.hpp) with
/// theta_field = psi - placement.theta, so
///   n = placement.theta - field_heading + d_loc - d_robot.
/// Configure time, except world_to_field (noexcept, allocation-free).
#include "control/localization/localization_config.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::sim {

struct FieldPlacement {
  double x_m = 0.0, y_m = 0.0;  ///< the field's centre spot in the world
  double theta_rad = 0.0;       ///< the field's +x axis from world +x, counterclockwise
};

/// The placement that puts a robot at `robot_in_world` (x, y, yaw in the world) at
/// `start_in_field`.
FieldPlacement place_field(const control::FieldPose& robot_in_world,
                           const control::FieldPose& start_in_field) noexcept;

/// A planar pose in the world, in the field frame.
control::FieldPose world_to_field(const FieldPlacement& placement,
                                  const control::FieldPose& in_world) noexcept;

/// The simulated magnetic north (rad from world +x) for which the estimator's reading over
/// `placement` is what `compass` expects (see top).
double magnetic_north_for(const FieldPlacement& placement, const control::CompassModel& compass,
                          double robot_declination_rad) noexcept;

}  // namespace capstep::sim
