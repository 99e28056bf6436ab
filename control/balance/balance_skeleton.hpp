#pragma once
/// A first balance config for a robot (`capstep init`), every geometric value from the model
/// (RobotGeometry) with a comment saying where it came from; the timing scaled from the shipped
/// robot by omega (the same omega T), the rest the shipped robot's values. `capstep identify`
/// then measures alpha and delta on the simulated robot and writes them. Configure time only.
#include <string>
#include <vector>

#include "control/kinematics/robot_geometry.hpp"

namespace capstep::control {

/// The balance config text (config/balance.yaml's keys) for a robot of geometry `g`, measured on
/// `urdf_path` (named in the comments).
std::string make_balance_skeleton(const RobotGeometry& g, const std::string& urdf_path);

/// A compliant actuation config (config/actuation.yaml's keys) with every joint stiff and the
/// given servo models (config names) listed with their data-sheet stall currents.
std::string make_actuation_skeleton(const std::vector<std::string>& servo_models);

}  // namespace capstep::control
