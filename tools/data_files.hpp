#pragma once
/// Where the `capstep` command finds the robot's URDF and configs: the source tree it was built
/// from, else the installed data folder (share/capstep).
#include <filesystem>
#include <string>

namespace capstep::tools {

inline std::string data_file(const std::string& relative) {
  const std::filesystem::path src = std::filesystem::path(CAPSTEP_DATA_DIR) / relative;
  if (std::filesystem::exists(src)) return src.string();
  return (std::filesystem::path(CAPSTEP_INSTALL_DATA_DIR) / relative).string();
}

/// The robot files every subcommand takes, with --urdf/--robot-config/--sim-config/--config/
/// --actuation-config.
struct RobotFiles {
  std::string urdf = data_file("models/teensize.urdf");
  std::string robot_config = data_file("config/robot.yaml");
  std::string sim_config = data_file("config/sim.yaml");
  std::string balance_config = data_file("config/balance.yaml");
  std::string actuation_config = data_file("config/actuation.yaml");
};

}  // namespace capstep::tools
