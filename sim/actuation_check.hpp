#pragma once
/// The compliant actuation (control/actuation) computes its feed-forward offsets from the servos'
/// position stiffness at the Position P Gain it is configured with; the simulated servos must run
/// that gain, or the offsets produce the wrong torque. Checked once at configure time.
#include "control/actuation/actuation_config.hpp"
#include "control/model/robot_model.hpp"
#include "sim/simulation.hpp"

namespace capstep::sim {

/// Throws std::invalid_argument naming the joint, both gains and the two files when a joint that
/// is compliant (a stiffness below 1) or has feed-forward runs another P gain in the simulation.
void check_actuation_gains(const control::RobotModel& model,
                           const control::ActuationConfig& actuation, const Simulation& simulation);

}  // namespace capstep::sim
