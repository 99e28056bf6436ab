// Fuzzes the YAML config loaders (balance, robot, simulator, actuation, hardware) with arbitrary
// text; the first byte picks the loader. Invariant: bad input is a std::exception with a message, never a
// crash, a hang or undefined behaviour (ASan/UBSan).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_config.hpp"
#include "control/model/robot_config.hpp"
#include "control/model/robot_model.hpp"
#include "sim/sim_config.hpp"
#include "tools/process/hardware_config.hpp"

namespace {
const capstep::control::RobotModel& model() {
  static const capstep::control::RobotModel m = capstep::control::RobotModel::load(
      CAPSTEP_SOURCE_DIR "/models/teensize.urdf", CAPSTEP_SOURCE_DIR "/config/robot.yaml");
  return m;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 5) {
      case 0:
        capstep::control::parse_balance_config(text, "balance.yaml");
        break;
      case 1:
        capstep::control::parse_robot_config(text, "robot.yaml");
        break;
      case 2:
        capstep::sim::parse_sim_config(text, "sim.yaml").validate();
        break;
      case 3:
        capstep::control::parse_actuation_config(text, "actuation.yaml", model());
        break;
      default:
        capstep::tools::parse_hardware_config(text, "hardware.yaml", model());
        break;
    }
  } catch (const std::exception&) {
    // Refused with a message.
  }
  return 0;
}
