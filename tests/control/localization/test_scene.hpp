#pragma once
// Hand-made scenes for the localization tests: the shipped field and configs, and noise-free
// detections of what a camera looking straight ahead sees from a pose (control/ cannot use the
// simulator's perception, sim/field/, which is above it).
#include <cmath>
#include <numbers>
#include <string>

#include "control/localization/localization_config.hpp"
#include "control/localization/observation_model.hpp"
#include "control/world/field_loader.hpp"

namespace capstep::test {

inline const control::FieldModel& shipped_field() {
  static const control::FieldModel f =
      control::load_field_model(std::string(CAPSTEP_SOURCE_DIR) + "/config/field.yaml");
  return f;
}

inline control::LocalizationConfig shipped_localization() {
  return control::load_localization_config(std::string(CAPSTEP_SOURCE_DIR) +
                                           "/config/localization.yaml");
}

/// Point landmarks and lines within `range_m` and `fov_rad`/2 of straight ahead, without noise.
inline control::DetectionFrame visible_scene(const control::FieldPose& pose, double fov_rad = 1.57,
                                             double range_m = 5.0) {
  control::DetectionFrame frame;
  auto keep = [&](const control::Detection& d) {
    if (d.distance_m > 0.3 && d.distance_m < range_m && std::abs(d.bearing_rad) < 0.5 * fov_rad)
      frame.add(d);
  };
  for (const control::Landmark& lm : shipped_field().landmarks())
    keep(control::expected_detection(pose, lm));
  for (const control::LineSegment& line : shipped_field().lines()) {
    control::Detection d;
    if (control::expected_line_detection(pose, line, d)) keep(d);
  }
  return frame;
}

}  // namespace capstep::test
