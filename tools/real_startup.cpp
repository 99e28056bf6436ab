#include "tools/real_startup.hpp"

#include <cstdio>

#include "rt/stop_signal.hpp"
#include "tools/command_registry.hpp"

namespace capstep::tools {

std::unique_ptr<RealRig>
start_real_robot(const control::RobotModel &model,
                 const control::ActuationConfig &actuation,
                 const HardwareConfig &hw, const std::string &command) {
  // From here a signal no longer kills the process: before torque is on it ends
  // the start-up at the next state, after it the caller's loop handles it.
  rt::install_stop_signal_handlers();
  try {
    return std::make_unique<RealRig>(
        model, actuation, hw, [](RobotState s, const std::string &detail) {
          if (rt::stop_signal_received())
            throw StartupError(
                s, "a signal arrived during start-up; stopped before " +
                       std::string(to_string(s)) + ", torque was not enabled");
          std::printf("state: %s: %s\n", to_string(s), detail.c_str());
          std::fflush(stdout);
        });
  } catch (const StartupError &e) {
    std::fprintf(stderr, "capstep %s: start-up refused in %s: %s\n",
                 command.c_str(), to_string(e.state), e.what());
    throw ExitCode{kStartupRefused};
  }
}

} // namespace capstep::tools
