#pragma once
/// Builds the simulator's RobotDescription from control's RobotModel, so the simulated robot is
/// exactly the robot the controller models: the same links, masses, CoMs, inertias, collision
/// shapes, joint axes, zero pose, limits, joint order, servos, IMU mount and standing pose.
///
/// What the model does not carry and this adapter adds (additive, sim side only):
/// - fixed links (sole frames, the IMU board) are lumped into their moving parent body: mass,
///   CoM and inertia combined by the parallel-axis theorem, shapes moved along;
/// - the foot bodies are the bodies holding the model's sole frames;
/// - servo stall currents (the model has stall torque and no-load speed): from the e-manual at
///   12 V, MX-106(2.0) 5.2 A, MX-64(2.0) 4.1 A, MX-28(2.0) 1.4 A, scaled with the supply voltage
///   (a DC motor's stall current is V/R); two servos in parallel double torque and current;
/// - the motors' rotor inertia reflected through the gearbox (servo_reflected_inertia_kg_m2), which
///   the world adds to each driven link. A 0.15 kg foot alone has ~4e-4 kg*m^2 about its ankle,
///   ten times less than an MX-106's reflected rotor: without it the swing foot's servo law is
///   integrated unstably at 1 ms (h b / I = 4 > 2) and the foot flaps in the air.
#include "control/model/robot_model.hpp"
#include "sim/robot_description.hpp"

namespace capstep::sim {

/// Throws std::invalid_argument if a moving body ends up massless or a sole/IMU link is missing.
RobotDescription describe_robot(const control::RobotModel& model);

/// Stall current (A) of one servo of `model` at `supply_v`.
double servo_stall_current_a(control::ServoModel model, double supply_v) noexcept;

/// Rotor inertia of one servo of `model` reflected to its output, J_rotor G^2 (kg*m^2).
double servo_reflected_inertia_kg_m2(control::ServoModel model) noexcept;

}  // namespace capstep::sim
