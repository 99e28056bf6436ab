#pragma once
/// The figures of a robot's model that its balance and gait parameters derive from, measured in
/// the standing pose with the trunk upright: what `capstep init` writes into a new balance config
/// and what the balance config is checked against at load (control/balance/balance_model_check).
/// Configure time only.
#include <string>
#include <vector>

#include "control/model/robot_model.hpp"

namespace capstep::control {

struct RobotGeometry {
  double com_height_m = 0.0;    ///< CoM above the mean sole height, standing pose
  double omega = 0.0;           ///< sqrt(g / com_height_m) [1/s]
  double hip_width_m = 0.0;     ///< lateral distance of the two hip frames (leg_chain.hpp)
  double leg_height_m = 0.0;    ///< hip frame origin above the sole, standing pose (left leg)
  double straight_leg_m = 0.0;  ///< hip-to-sole distance with the leg's angles at zero
  /// Hip-to-sole distance with the knee at its most bent limit (the IK cannot come closer) [m].
  double folded_leg_m = 0.0;
  double sole_spacing_m = 0.0;     ///< lateral distance of the two soles, standing pose
  double foot_length_m = 0.0;      ///< foot collision extent along the sole's x
  double foot_width_m = 0.0;       ///< foot collision extent along the sole's y
  double foot_centre_x_m = 0.0;    ///< centre of the foot's extent ahead of the sole origin
  double com_x_over_sole_m = 0.0;  ///< CoM ahead of the soles' mean origin, standing pose
  bool soles_level = false;        ///< both soles' z axes within 1 deg of the trunk's z, standing
  /// The largest lateral foot-to-foot distance a step can reach at leg_height_m with straight
  /// legs splayed: hip_width + 2 sqrt(straight^2 - leg_height^2) [m].
  double max_lateral_step_m = 0.0;
};

/// Measures `model` (its standing pose from the robot config).
RobotGeometry measure_robot_geometry(const RobotModel& model);

/// A standing pose with bent knees for `model`'s legs, as "joint: degrees" config lines: hip pitch
/// -hip_deg, knee +2 hip_deg, ankle pitch -hip_deg (joints 2, 3, 4 of each leg), each signed by
/// its axis's direction along the trunk's y at q = 0, so the knees bend forward and the soles stay
/// parallel to the trunk. Clamped to the joint limits.
std::vector<std::string> bent_knee_standing_pose(const RobotModel& model, double hip_deg);

/// What is wrong with a standing pose (empty if nothing): soles not level or not at one height,
/// the CoM not above the feet.
std::string check_standing_pose(const RobotGeometry& geometry);

}  // namespace capstep::control
