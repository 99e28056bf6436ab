#include "control/localization/localization_run_config.hpp"

#include <numbers>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
const std::string kExample = "config/localization_run.yaml";

double whole(const YamlContext& c, const YAML::Node& n, const std::string& path, double lo,
             double hi) {
  const double v = get_double(c, n, path, lo, hi);
  if (v != static_cast<double>(static_cast<std::uint64_t>(v)))
    c.fail(n, path, "not a whole number", "write a whole number");
  return v;
}

}  // namespace

LocalizationRunConfig localization_run_config_from_string(const std::string& text,
                                                          const std::string& file) {
  const YamlContext c{file, kExample};
  const YAML::Node root = load_yaml_text(c, text);
  check_keys(c, root, "",
             {"in_simulation", "on_robot", "rate_hz", "ring_capacity", "start_pose", "seed"});
  LocalizationRunConfig cfg;
  cfg.in_simulation = get_bool(c, root["in_simulation"], "in_simulation");
  cfg.on_robot = get_bool(c, root["on_robot"], "on_robot");
  cfg.rate_hz = get_double(c, root["rate_hz"], "rate_hz", 0.5, 100.0);
  cfg.ring_capacity =
      static_cast<std::size_t>(whole(c, root["ring_capacity"], "ring_capacity", 2, 4096));
  if ((cfg.ring_capacity & (cfg.ring_capacity - 1)) != 0)
    c.fail(root["ring_capacity"], "ring_capacity", "not a power of two",
           "write a power of two (8, 16, 32, ...)");
  const YAML::Node p = root["start_pose"];
  check_keys(c, p, "start_pose", {"x_m", "y_m", "theta_deg", "sigma_xy_m", "sigma_theta_deg"});
  cfg.start_pose.x_m = get_double(c, p["x_m"], "start_pose.x_m", -20.0, 20.0);
  cfg.start_pose.y_m = get_double(c, p["y_m"], "start_pose.y_m", -20.0, 20.0);
  cfg.start_pose.theta_rad =
      wrap_angle(get_double(c, p["theta_deg"], "start_pose.theta_deg", -360.0, 360.0) * kDegToRad);
  cfg.start_sigma_xy_m = get_double(c, p["sigma_xy_m"], "start_pose.sigma_xy_m", 0.0, 20.0);
  cfg.start_sigma_theta_rad =
      get_double(c, p["sigma_theta_deg"], "start_pose.sigma_theta_deg", 0.0, 180.0) * kDegToRad;
  cfg.seed = static_cast<std::uint64_t>(whole(c, root["seed"], "seed", 0, 1e15));
  return cfg;
}

LocalizationRunConfig load_localization_run_config(const std::string& path) {
  return localization_run_config_from_string(read_config_file(path, kExample), path);
}

}  // namespace capstep::control
