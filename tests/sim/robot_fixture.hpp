#pragma once
// The shipped robot (models/teensize.urdf + config/robot.yaml) and simulator config for tests.
#include "control/model/robot_model.hpp"
#include "sim/model_adapter.hpp"
#include "sim/sim_config.hpp"

#include <string>

namespace capstep::sim::testing {

inline const control::RobotModel& shipped_model() {
  static const control::RobotModel model =
      control::RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return model;
}

inline const RobotDescription& shipped_robot() {
  static const RobotDescription robot = describe_robot(shipped_model());
  return robot;
}

inline SimConfig shipped_sim_config() {
  return load_sim_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/sim.yaml");
}

}  // namespace capstep::sim::testing
