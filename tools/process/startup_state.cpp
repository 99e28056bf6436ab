#include "tools/process/startup_state.hpp"

namespace capstep::tools {

const char* to_string(RobotState s) noexcept {
  switch (s) {
    case RobotState::open_devices: return "open_devices";
    case RobotState::probe_servos: return "probe_servos";
    case RobotState::check_supply: return "check_supply";
    case RobotState::configure_servos: return "configure_servos";
    case RobotState::enable_torque: return "enable_torque";
    case RobotState::standing_up: return "standing_up";
    case RobotState::running: return "running";
    case RobotState::finishing_step: return "finishing_step";
    case RobotState::standing: return "standing";
    case RobotState::sitting_down: return "sitting_down";
    case RobotState::torque_off: return "torque_off";
    case RobotState::done: return "done";
  }
  return "?";
}

}  // namespace capstep::tools
