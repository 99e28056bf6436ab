#pragma once
/// Parameters of the simulated perception, compass and kinematic walker, loaded from
/// config/perception.yaml. Every key is checked (control/model/yaml_checks.hpp); errors name the
/// file, the line, the key and the fix. Angles in the file in degrees, in the struct in radians.
#include <array>
#include <string>

#include "control/world/field_model.hpp"

namespace capstep::sim {

struct CameraParams {
  double fov_rad = 1.57;
  double min_distance_m = 0.3;
  double max_distance_m = 5.0;
  double head_pan_amplitude_rad = 1.05;
  double head_pan_period_s = 4.0;
  double frame_rate_hz = 10.0;
};

struct DetectionNoise {
  double sigma_distance_m = 0.05;
  double sigma_distance_per_m = 0.06;
  double sigma_bearing_rad = 0.035;
  double sigma_orientation_rad = 0.14;
  double miss_rate = 0.2;
  double false_positives_per_frame = 0.1;
};

struct SimulatedCompass {
  double field_heading_rad = 0.0;
  double declination_rad = 0.0;
  double bias_rad = 0.087;
  double sigma_rad = 0.17;
};

struct WalkerParams {
  double step_s = 0.01;
  double command_interval_s = 3.0;
  std::array<double, 2> speed_x_m_s{-0.1, 0.3};
  std::array<double, 2> speed_y_m_s{-0.1, 0.1};
  std::array<double, 2> turn_rate_rad_s{-0.52, 0.52};
  double acceleration_m_s2 = 0.3;
  double angular_acceleration_rad_s2 = 1.05;
  double field_margin_m = 0.3;
  double odometry_scale_sigma = 0.05;
  double odometry_sigma_per_m = 0.05;
};

struct PerceptionConfig {
  CameraParams camera;
  DetectionNoise detections;
  control::Point2 ball_in_field{1.0, 0.5};
  SimulatedCompass compass;
  WalkerParams walker;
};

PerceptionConfig load_perception_config(const std::string& path);
/// Same from text; `file` names it in messages.
PerceptionConfig perception_config_from_string(const std::string& text, const std::string& file);

}  // namespace capstep::sim
