#pragma once
/// Parameters of the particle-filter localization, loaded from config/localization.yaml. Every
/// key is checked (control/model/yaml_checks.hpp): unknown, duplicate or missing keys and
/// out-of-range values are errors naming the file, the line, the key and the fix. Angles in the
/// file in degrees (`_deg`), in the struct in radians. Configure time only.
#include <array>
#include <string>

#include "control/world/field_model.hpp"

namespace capstep::control {

/// How an ambiguous detection is associated with a landmark of its type, per particle.
enum class Association : unsigned char {
  sampled,         ///< drawn with probability proportional to each candidate's likelihood
  max_likelihood,  ///< the most likely candidate
};

/// Linear motion model: std per component = base + gain . (|dx|, |dy|, |dtheta|).
struct MotionNoise {
  std::array<double, 3> base_std{0.004, 0.004, 0.007};  ///< m, m, rad
  std::array<std::array<double, 3>, 3> gain{};          ///< rows: dx, dy, dtheta
};

/// Noise of one landmark type's detections.
struct ObservationNoise {
  double sigma_distance_m = 0.1;
  double sigma_distance_per_m = 0.1;  ///< added per metre of observed distance
  double sigma_bearing_rad = 0.09;
  double sigma_orientation_rad = 0.35;
  double outlier = 0.1;  ///< weight of the uniform part of the mixture, in [0, 1)
};

/// The compass as an observation of the heading.
struct CompassModel {
  bool use = true;
  double field_heading_rad = 0.0;  ///< true heading of the field's +x axis
  double declination_rad = 0.0;    ///< added to the reading
  double sigma_rad = 0.44;
  double outlier = 0.05;
};

struct RecoveryParams {
  double alpha_slow = 0.01;
  double alpha_fast = 0.2;
  double min_injection = 0.0;
  double max_injection = 0.2;
};

struct ModeParams {
  double radius_m = 0.5;
  double angle_rad = 0.52;
  double min_weight = 0.1;
  int max_modes = 6;
};

struct LocalizationConfig {
  int particles = 1000;
  Association association = Association::sampled;
  MotionNoise motion;
  std::array<ObservationNoise, kLandmarkTypes> observations{};  ///< by LandmarkType
  /// Exponent on the detections' likelihood: detections of one frame are not independent (one
  /// camera pose error moves them all), so each counts for less than a full observation.
  double observation_discount = 0.4;
  CompassModel compass;
  double ess_fraction = 0.5;
  RecoveryParams recovery;
  double outside_margin_m = 0.7;
  double outside_weight = 0.01;
  ModeParams modes;
};

LocalizationConfig load_localization_config(const std::string& path);
/// Same from text; `file` names it in messages.
LocalizationConfig localization_config_from_string(const std::string& text,
                                                   const std::string& file);
/// "sampled" / "max_likelihood".
const char* association_name(Association a) noexcept;

}  // namespace capstep::control
