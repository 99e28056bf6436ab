#pragma once
/// The start-up and shutdown states of `capstep run --hw real`, in order. Start-up runs the
/// first ones before the loop (configure-time: may allocate, wait and throw); the loop runs the
/// rest (tools/process/lifecycle.hpp). The status line and the log show the state by name.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace capstep::tools {

enum class RobotState : std::uint8_t {
  // before the loop
  open_devices,      ///< open the serial ports (lock them) and the CAN IMU
  probe_servos,      ///< ping every servo, check its model number; wait for an IMU sample
  check_supply,      ///< voltage >= minimum and temperature <= limit on every servo
  configure_servos,  ///< return delay, status return level, operating mode, gains
  enable_torque,     ///< goals = present positions, then torque on
  // in the loop
  standing_up,     ///< bounded move from where the robot is to the standing pose
  running,         ///< the controller: standing and stepping
  finishing_step,  ///< shutdown asked: the step in the air lands
  standing,        ///< both feet down, standing for shutdown.stand_s
  sitting_down,    ///< bounded move to the crouch pose
  torque_off,      ///< torque disabled (also at once on a second signal)
  done,
};

const char* to_string(RobotState s) noexcept;

/// Start-up refused: the message is one line naming the device (bus, joint, servo ID) and the
/// fix. `state` is where it stopped.
struct StartupError : std::runtime_error {
  StartupError(RobotState s, const std::string& what) : std::runtime_error(what), state(s) {}
  RobotState state;
};

}  // namespace capstep::tools
