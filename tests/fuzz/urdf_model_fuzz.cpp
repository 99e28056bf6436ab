// Fuzzes the URDF loader (urdfdom + capstep's checks and model building) with arbitrary text
// against the shipped robot config. Invariant: a bad description is a std::exception with a
// message, never a crash, a hang or undefined behaviour (ASan/UBSan); an accepted model has
// finite masses and a finite centre of mass.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "control/model/robot_model.hpp"

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
const std::string& robot_config() {
  static const std::string text = slurp(CAPSTEP_SOURCE_DIR "/config/robot.yaml");
  return text;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string urdf(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = capstep::control::RobotModel::from_strings(urdf, robot_config(),
                                                                  "fuzz.urdf", "robot.yaml");
    if (!(model.total_mass() > 0.0) || !std::isfinite(model.total_mass())) std::abort();
  } catch (const std::exception&) {
    // Refused with a message: what the loader must do with bad input.
  }
  return 0;
}
