#pragma once
/// How the robot process runs the localization (config/localization_run.yaml): on which
/// hardware, at which rate, from which starting pose. Every key is checked
/// (control/model/yaml_checks.hpp): unknown, duplicate or missing keys and out-of-range values
/// are errors naming the file, the line, the key and the fix. Angles in the file in degrees, in
/// the struct in radians. Configure time only.
#include <cstddef>
#include <cstdint>
#include <string>

#include "control/world/field_observations.hpp"

namespace capstep::control {

struct LocalizationRunConfig {
  bool in_simulation = true;  ///< `capstep run --hw sim`
  bool on_robot = true;       ///< `--hw hil` and `--hw real` (odometry and compass only)
  double rate_hz = 10.0;
  std::size_t ring_capacity = 16;
  FieldPose start_pose;  ///< field frame
  double start_sigma_xy_m = 0.3;
  double start_sigma_theta_rad = 0.26;
  std::uint64_t seed = 7;
};

LocalizationRunConfig load_localization_run_config(const std::string& path);
/// Same from text; `file` names it in messages.
LocalizationRunConfig localization_run_config_from_string(const std::string& text,
                                                          const std::string& file);

}  // namespace capstep::control
