#include "control/behavior/fall_config.hpp"

#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
const std::string kExample = "config/falls.yaml";
}  // namespace

FallConfig fall_config_from_string(const std::string& text, const std::string& file) {
  const YamlContext c{file, kExample};
  const YAML::Node root = load_yaml_text(c, text);
  check_keys(c, root, "",
             {"early_tilt_deg", "falling_tilt_rate_deg_s", "falling_tilt_deg", "lying_tilt_deg",
              "still_rate_deg_s", "still_time_s", "side_margin_deg", "rate_filter_tau_s",
              "protect_stiffness", "protect_timeout_s"});
  FallConfig f;
  auto deg = [&](const char* key, double lo, double hi) {
    return get_double(c, root[key], key, lo, hi) * kDegToRad;
  };
  f.early_tilt_rad = deg("early_tilt_deg", 1.0, 80.0);
  f.falling_tilt_rate_rad_s = deg("falling_tilt_rate_deg_s", 1.0, 2000.0);
  f.falling_tilt_rad = deg("falling_tilt_deg", 1.0, 89.0);
  f.lying_tilt_rad = deg("lying_tilt_deg", 30.0, 179.0);
  f.still_rate_rad_s = deg("still_rate_deg_s", 0.1, 500.0);
  f.still_time_s = get_double(c, root["still_time_s"], "still_time_s", 0.0, 10.0);
  f.side_margin_rad = deg("side_margin_deg", 1.0, 89.0);
  f.rate_filter_tau_s = get_double(c, root["rate_filter_tau_s"], "rate_filter_tau_s", 0.0, 1.0);
  f.protect_stiffness = get_double(c, root["protect_stiffness"], "protect_stiffness", 0.0, 1.0);
  f.protect_timeout_s = get_double(c, root["protect_timeout_s"], "protect_timeout_s", 0.1, 60.0);
  if (f.falling_tilt_rad <= f.early_tilt_rad) {
    c.fail(root["falling_tilt_deg"], "falling_tilt_deg", "not above early_tilt_deg",
           "make falling_tilt_deg larger than early_tilt_deg");
  }
  return f;
}

FallConfig load_fall_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read; start from " + kExample);
  std::stringstream s;
  s << in.rdbuf();
  return fall_config_from_string(s.str(), path);
}

}  // namespace capstep::control
