#pragma once
/// A balance config checked against the robot it is to drive (configure time): values taken from
/// another robot, or typed wrong, would otherwise run with every gait target clamped or the feet
/// colliding. Each error names the file, the line, the key, the value and the model's limit.
///
/// Checks (RobotGeometry from the model's standing pose):
///   gait.leg_height      < the straight leg's hip-to-sole distance, > the folded leg's
///   gait.hip_width       = the model's hip width within 1 mm (the gait's feet are placed from it)
///   controller.min_step_size >= the foot width (closer feet collide)
///   controller.max_step_size <= the widest lateral step the legs reach at leg_height
///   controller.nominal_step_size in [min_step_size, max_step_size]
///   gait.sway_amplitude  <= half the hip width (beyond it the trunk leaves the stance foot's hip)
///   controller.delta     <= max_step_size / 2
///   gait.step_height     < the straight leg minus leg_height plus the leg's fold (reachable lift)
#include <string>

#include "control/balance/balance_config.hpp"
#include "control/kinematics/robot_geometry.hpp"
#include "control/model/robot_model.hpp"

namespace capstep::control {

/// Throws std::runtime_error "<file>:<line>: <key>: <value> ... ; <the limit and the fix>" on the
/// first value that does not fit. `yaml_text` is the file's text (for the line numbers).
void check_balance_against_model(const BalanceConfig& config, const RobotGeometry& geometry,
                                 const std::string& file, const std::string& yaml_text);

/// load_balance_config(path) and the check above against `model`.
BalanceConfig load_balance_config(const std::string& path, const RobotModel& model);

}  // namespace capstep::control
