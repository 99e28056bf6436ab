#pragma once
/// Where the `capstep` command finds the robot's URDF and configs: the source tree it was built
/// from, else the installed data folder (share/capstep).
#include <CLI/CLI.hpp>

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

/// --urdf, --robot-config, --sim-config, --config and --actuation-config for `files`.
inline void add_robot_file_options(CLI::App* cmd, RobotFiles& files) {
  cmd->add_option("--urdf", files.urdf, "Robot URDF")->capture_default_str();
  cmd->add_option("--robot-config", files.robot_config, "Robot config")->capture_default_str();
  cmd->add_option("--sim-config", files.sim_config, "Simulator config")->capture_default_str();
  cmd->add_option("--config", files.balance_config, "Balance config")->capture_default_str();
  cmd->add_option("--actuation-config", files.actuation_config, "Compliant actuation config")
      ->capture_default_str();
}

}  // namespace capstep::tools
