#include "sim/field/perception_config.hpp"

#include <numbers>
#include <stdexcept>

#include "control/model/yaml_checks.hpp"

namespace capstep::sim {
namespace {

using control::check_keys;
using control::get_double;
using control::YamlContext;

constexpr double kDegToRad = std::numbers::pi / 180.0;
const std::string kExample = "config/perception.yaml";

std::array<double, 2> get_range(const YamlContext& c, const YAML::Node& n, const std::string& path,
                                double lo, double hi) {
  if (!n.IsSequence() || n.size() != 2)
    c.fail(n, path, "expected [lowest, highest]", "write two numbers, e.g. [-0.1, 0.3]");
  const std::array<double, 2> r{get_double(c, n[0], path + "[0]", lo, hi),
                                get_double(c, n[1], path + "[1]", lo, hi)};
  if (r[1] < r[0]) c.fail(n, path, "highest below lowest", "write the lower bound first");
  return r;
}

}  // namespace

PerceptionConfig perception_config_from_string(const std::string& text, const std::string& file) {
  const YamlContext c{file, kExample};
  const YAML::Node root = control::load_yaml_text(c, text);
  check_keys(c, root, "", {"camera", "detections", "ball", "compass", "walker"});
  PerceptionConfig p;

  const YAML::Node cam = root["camera"];
  check_keys(c, cam, "camera",
             {"fov_deg", "min_distance_m", "max_distance_m", "head_pan_amplitude_deg",
              "head_pan_period_s", "frame_rate_hz"});
  p.camera.fov_rad = get_double(c, cam["fov_deg"], "camera.fov_deg", 1.0, 360.0) * kDegToRad;
  p.camera.min_distance_m = get_double(c, cam["min_distance_m"], "camera.min_distance_m", 0.0, 5.0);
  p.camera.max_distance_m =
      get_double(c, cam["max_distance_m"], "camera.max_distance_m", 0.1, 50.0);
  if (p.camera.max_distance_m <= p.camera.min_distance_m)
    c.fail(cam["max_distance_m"], "camera.max_distance_m", "not beyond min_distance_m",
           "make max_distance_m larger than min_distance_m");
  p.camera.head_pan_amplitude_rad =
      get_double(c, cam["head_pan_amplitude_deg"], "camera.head_pan_amplitude_deg", 0.0, 180.0) *
      kDegToRad;
  p.camera.head_pan_period_s =
      get_double(c, cam["head_pan_period_s"], "camera.head_pan_period_s", 0.1, 600.0);
  p.camera.frame_rate_hz = get_double(c, cam["frame_rate_hz"], "camera.frame_rate_hz", 0.1, 200.0);

  const YAML::Node d = root["detections"];
  check_keys(c, d, "detections",
             {"sigma_distance_m", "sigma_distance_per_m", "sigma_bearing_deg",
              "sigma_orientation_deg", "miss_rate", "false_positives_per_frame"});
  auto num = [&](const YAML::Node& n, const std::string& path, const char* key, double lo,
                 double hi) { return get_double(c, n[key], path + "." + key, lo, hi); };
  p.detections.sigma_distance_m = num(d, "detections", "sigma_distance_m", 0.0, 5.0);
  p.detections.sigma_distance_per_m = num(d, "detections", "sigma_distance_per_m", 0.0, 2.0);
  p.detections.sigma_bearing_rad = num(d, "detections", "sigma_bearing_deg", 0.0, 90.0) * kDegToRad;
  p.detections.sigma_orientation_rad =
      num(d, "detections", "sigma_orientation_deg", 0.0, 180.0) * kDegToRad;
  p.detections.miss_rate = num(d, "detections", "miss_rate", 0.0, 1.0);
  p.detections.false_positives_per_frame =
      num(d, "detections", "false_positives_per_frame", 0.0, 10.0);

  const YAML::Node b = root["ball"];
  check_keys(c, b, "ball", {"x_m", "y_m"});
  p.ball_in_field = {num(b, "ball", "x_m", -50.0, 50.0), num(b, "ball", "y_m", -50.0, 50.0)};

  const YAML::Node k = root["compass"];
  check_keys(c, k, "compass", {"field_heading_deg", "declination_deg", "bias_deg", "sigma_deg"});
  p.compass.field_heading_rad = num(k, "compass", "field_heading_deg", -360.0, 360.0) * kDegToRad;
  p.compass.declination_rad = num(k, "compass", "declination_deg", -180.0, 180.0) * kDegToRad;
  p.compass.bias_rad = num(k, "compass", "bias_deg", -180.0, 180.0) * kDegToRad;
  p.compass.sigma_rad = num(k, "compass", "sigma_deg", 0.0, 180.0) * kDegToRad;

  const YAML::Node w = root["walker"];
  check_keys(c, w, "walker",
             {"step_s", "command_interval_s", "speed_x_m_s", "speed_y_m_s", "turn_rate_deg_s",
              "acceleration_m_s2", "angular_acceleration_deg_s2", "field_margin_m",
              "odometry_scale_sigma", "odometry_sigma_per_m"});
  p.walker.step_s = num(w, "walker", "step_s", 1e-4, 0.1);
  p.walker.command_interval_s = num(w, "walker", "command_interval_s", 0.01, 3600.0);
  p.walker.speed_x_m_s = get_range(c, w["speed_x_m_s"], "walker.speed_x_m_s", -2.0, 2.0);
  p.walker.speed_y_m_s = get_range(c, w["speed_y_m_s"], "walker.speed_y_m_s", -2.0, 2.0);
  const auto turn = get_range(c, w["turn_rate_deg_s"], "walker.turn_rate_deg_s", -360.0, 360.0);
  p.walker.turn_rate_rad_s = {turn[0] * kDegToRad, turn[1] * kDegToRad};
  p.walker.acceleration_m_s2 = num(w, "walker", "acceleration_m_s2", 0.01, 20.0);
  p.walker.angular_acceleration_rad_s2 =
      num(w, "walker", "angular_acceleration_deg_s2", 1.0, 3600.0) * kDegToRad;
  p.walker.field_margin_m = num(w, "walker", "field_margin_m", 0.0, 5.0);
  p.walker.odometry_scale_sigma = num(w, "walker", "odometry_scale_sigma", 0.0, 1.0);
  p.walker.odometry_sigma_per_m = num(w, "walker", "odometry_sigma_per_m", 0.0, 2.0);
  return p;
}

PerceptionConfig load_perception_config(const std::string& path) {
  return perception_config_from_string(control::read_config_file(path, kExample), path);
}

}  // namespace capstep::sim
