#include "control/localization/localization_config.hpp"

#include <numbers>
#include <stdexcept>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
const std::string kExample = "config/localization.yaml";

std::array<double, 3> get_triple(const YamlContext& c, const YAML::Node& n, const std::string& path,
                                 double lo, double hi) {
  if (!n.IsSequence() || n.size() != 3)
    c.fail(n, path, "expected three numbers", "write [per |dx|, per |dy|, per |dtheta|]");
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i)
    v[i] = get_double(c, n[i], path + "[" + std::to_string(i) + "]", lo, hi);
  return v;
}

bool has_orientation(LandmarkType t) {
  return t == LandmarkType::l_corner || t == LandmarkType::t_junction ||
         t == LandmarkType::x_crossing;
}

ObservationNoise get_noise(const YamlContext& c, const YAML::Node& n, const std::string& path,
                           LandmarkType t) {
  if (has_orientation(t))
    check_keys(c, n, path,
               {"sigma_distance_m", "sigma_distance_per_m", "sigma_bearing_deg",
                "sigma_orientation_deg", "outlier"});
  else
    check_keys(c, n, path,
               {"sigma_distance_m", "sigma_distance_per_m", "sigma_bearing_deg", "outlier"});
  ObservationNoise o;
  auto num = [&](const char* key, double lo, double hi) {
    return get_double(c, n[key], yaml_join(path, key), lo, hi);
  };
  o.sigma_distance_m = num("sigma_distance_m", 1e-3, 10.0);
  o.sigma_distance_per_m = num("sigma_distance_per_m", 0.0, 2.0);
  o.sigma_bearing_rad = num("sigma_bearing_deg", 0.01, 90.0) * kDegToRad;
  if (has_orientation(t))
    o.sigma_orientation_rad = num("sigma_orientation_deg", 0.01, 180.0) * kDegToRad;
  o.outlier = num("outlier", 0.0, 0.99);
  return o;
}

}  // namespace

const char* association_name(Association a) noexcept {
  return a == Association::sampled ? "sampled" : "max_likelihood";
}

LocalizationConfig localization_config_from_string(const std::string& text,
                                                   const std::string& file) {
  const YamlContext c{file, kExample};
  const YAML::Node root = load_yaml_text(c, text);
  check_keys(c, root, "",
             {"particles", "association", "motion", "observations", "observation_discount",
              "compass", "resampling", "recovery", "outside_margin_m", "outside_weight", "modes"});
  LocalizationConfig cfg;
  cfg.particles = static_cast<int>(get_double(c, root["particles"], "particles", 10, 100000));
  if (static_cast<double>(cfg.particles) != root["particles"].as<double>())
    c.fail(root["particles"], "particles", "not a whole number", "write a whole particle count");
  const YAML::Node assoc = root["association"];
  const std::string a = assoc.IsScalar() ? assoc.Scalar() : "";
  if (a == "sampled")
    cfg.association = Association::sampled;
  else if (a == "max_likelihood")
    cfg.association = Association::max_likelihood;
  else
    c.fail(assoc, "association", "unknown association '" + a + "'",
           "write sampled or max_likelihood");

  const YAML::Node m = root["motion"];
  check_keys(
      c, m, "motion",
      {"base_std_x_m", "base_std_y_m", "base_std_theta_deg", "gain_x", "gain_y", "gain_theta"});
  cfg.motion.base_std = {
      get_double(c, m["base_std_x_m"], "motion.base_std_x_m", 0.0, 1.0),
      get_double(c, m["base_std_y_m"], "motion.base_std_y_m", 0.0, 1.0),
      get_double(c, m["base_std_theta_deg"], "motion.base_std_theta_deg", 0.0, 90.0) * kDegToRad};
  cfg.motion.gain = {get_triple(c, m["gain_x"], "motion.gain_x", 0.0, 5.0),
                     get_triple(c, m["gain_y"], "motion.gain_y", 0.0, 5.0),
                     get_triple(c, m["gain_theta"], "motion.gain_theta", 0.0, 5.0)};

  const YAML::Node o = root["observations"];
  check_keys(c, o, "observations",
             {"goal_post", "l_corner", "t_junction", "x_crossing", "penalty_mark", "line"});
  for (std::size_t t = 1; t < kLandmarkTypes; ++t) {
    const auto type = static_cast<LandmarkType>(t);
    const std::string key = landmark_type_name(type);
    cfg.observations[t] = get_noise(c, o[key], "observations." + key, type);
  }

  cfg.observation_discount =
      get_double(c, root["observation_discount"], "observation_discount", 0.01, 1.0);

  const YAML::Node k = root["compass"];
  check_keys(c, k, "compass",
             {"use", "field_heading_deg", "declination_deg", "sigma_deg", "outlier"});
  cfg.compass.use = get_bool(c, k["use"], "compass.use");
  cfg.compass.field_heading_rad =
      get_double(c, k["field_heading_deg"], "compass.field_heading_deg", -360.0, 360.0) * kDegToRad;
  cfg.compass.declination_rad =
      get_double(c, k["declination_deg"], "compass.declination_deg", -180.0, 180.0) * kDegToRad;
  cfg.compass.sigma_rad = get_double(c, k["sigma_deg"], "compass.sigma_deg", 0.1, 90.0) * kDegToRad;
  cfg.compass.outlier = get_double(c, k["outlier"], "compass.outlier", 0.0, 0.99);

  const YAML::Node r = root["resampling"];
  check_keys(c, r, "resampling", {"ess_fraction"});
  cfg.ess_fraction = get_double(c, r["ess_fraction"], "resampling.ess_fraction", 0.0, 1.0);

  const YAML::Node v = root["recovery"];
  check_keys(c, v, "recovery", {"alpha_slow", "alpha_fast", "min_injection", "max_injection"});
  cfg.recovery.alpha_slow = get_double(c, v["alpha_slow"], "recovery.alpha_slow", 0.0, 1.0);
  cfg.recovery.alpha_fast = get_double(c, v["alpha_fast"], "recovery.alpha_fast", 0.0, 1.0);
  cfg.recovery.min_injection =
      get_double(c, v["min_injection"], "recovery.min_injection", 0.0, 1.0);
  cfg.recovery.max_injection =
      get_double(c, v["max_injection"], "recovery.max_injection", 0.0, 1.0);
  if (cfg.recovery.alpha_fast < cfg.recovery.alpha_slow)
    c.fail(v["alpha_fast"], "recovery.alpha_fast", "slower than alpha_slow",
           "make alpha_fast at least alpha_slow (the fast average must react first)");
  if (cfg.recovery.max_injection < cfg.recovery.min_injection)
    c.fail(v["max_injection"], "recovery.max_injection", "below min_injection",
           "make max_injection at least min_injection");

  cfg.outside_margin_m = get_double(c, root["outside_margin_m"], "outside_margin_m", 0.0, 10.0);
  cfg.outside_weight = get_double(c, root["outside_weight"], "outside_weight", 1e-6, 1.0);

  const YAML::Node md = root["modes"];
  check_keys(c, md, "modes", {"radius_m", "angle_deg", "min_weight", "max_modes"});
  cfg.modes.radius_m = get_double(c, md["radius_m"], "modes.radius_m", 0.01, 10.0);
  cfg.modes.angle_rad = get_double(c, md["angle_deg"], "modes.angle_deg", 1.0, 180.0) * kDegToRad;
  cfg.modes.min_weight = get_double(c, md["min_weight"], "modes.min_weight", 0.0, 1.0);
  cfg.modes.max_modes = static_cast<int>(get_double(c, md["max_modes"], "modes.max_modes", 1, 32));
  return cfg;
}

LocalizationConfig load_localization_config(const std::string& path) {
  return localization_config_from_string(read_config_file(path, kExample), path);
}

}  // namespace capstep::control
