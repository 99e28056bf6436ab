#pragma once
/// Thresholds of the fall monitor (control/behavior/fall_monitor.hpp), loaded from
/// config/falls.yaml. Every key is checked (control/model/yaml_checks.hpp): unknown, duplicate
/// or missing keys and out-of-range values are errors naming the file, the line, the key and the
/// fix. Angles in the file in degrees (`_deg`), in the struct in radians. Configure time only.
#include <string>

namespace capstep::control {

struct FallConfig {
  double early_tilt_rad = 0.35;          ///< leaning this far, a fast tilt is a fall
  double falling_tilt_rate_rad_s = 1.0;  ///< tilting away from upright faster than this
  double falling_tilt_rad = 0.7;         ///< past this tilt, falling whatever the rate
  double lying_tilt_rad = 1.2;           ///< down: tilt past this ...
  double still_rate_rad_s = 0.3;         ///< ... and the trunk turning slower than this ...
  double still_time_s = 0.3;             ///< ... for this long
  double side_margin_rad = 0.5;          ///< trunk x within this of horizontal: on a side
  double rate_filter_tau_s = 0.02;       ///< low-pass of the tilt rate
  double protect_stiffness = 0.3;        ///< stiffness scale while falling (softer impact)
  /// `capstep run --fall-protect`: a robot still in the protective pose this long after the fall
  /// was seen is down even if the simulation saw no fall (it sank into the crouch): reset.
  double protect_timeout_s = 1.5;
};

FallConfig load_fall_config(const std::string& path);
/// Same from text; `file` names it in messages.
FallConfig fall_config_from_string(const std::string& text, const std::string& file);

}  // namespace capstep::control
