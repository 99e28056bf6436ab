#pragma once
/// The start-up of the robot's devices shared by `capstep run --hw real` and
/// `capstep motion play
/// --hw real`: installs the stop-signal handlers (a signal before torque is on
/// ends the start-up at the next state), runs tools::RealRig printing each
/// state as `state: <name>: <detail>`, and turns a refusal into one line on
/// stderr, `capstep <command>: start-up refused in <state>: <device>: <what>;
/// <fix>`, and exit code 3.
#include <memory>
#include <string>

#include "control/actuation/actuation_config.hpp"
#include "control/model/robot_model.hpp"
#include "tools/process/hardware_config.hpp"
#include "tools/process/real_rig.hpp"

namespace capstep::tools {

/// Exit code of a refused start-up (a device, a servo, the supply): distinct
/// from a usage error (2) and a crash (1), so a supervisor can tell "fix the
/// robot" from "fix the command".
inline constexpr int kStartupRefused = 3;

/// Torque is on and the robot holds where it is when this returns; throws
/// ExitCode{3} on a refusal (after printing it).
std::unique_ptr<RealRig>
start_real_robot(const control::RobotModel &model,
                 const control::ActuationConfig &actuation,
                 const HardwareConfig &hw, const std::string &command);

} // namespace capstep::tools
