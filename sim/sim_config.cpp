#include "sim/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

namespace capstep::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Reads one YAML mapping, remembering which keys were used so unknown ones are reported.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (node_ && node_.IsNull()) node_ = YAML::Node(YAML::NodeType::Undefined);  // keep defaults
    if (node_ && !node_.IsMap()) error(node_, path_, "must be a mapping of key: value");
  }

  [[noreturn]] void error(const YAML::Node& at, const std::string& field,
                          const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (at && at.Mark().line >= 0) os << ":" << at.Mark().line + 1;
    os << ": " << field << ": " << what;
    throw std::invalid_argument(os.str());
  }

  YAML::Node child(const std::string& key) {
    used_.insert(key);
    if (!node_) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node v = node_[key];
    return v && !v.IsNull() ? v : YAML::Node(YAML::NodeType::Undefined);
  }

  template <typename T>
  void get(const std::string& key, T& out, const char* type_hint) {
    const YAML::Node v = child(key);
    if (!v) return;
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      error(v, path_ + "." + key, std::string("expected ") + type_hint);
    }
  }
  void get_deg(const std::string& key, double& out_rad) {
    double deg = out_rad / kDeg;
    get(key, deg, "a number (degrees)");
    out_rad = deg * kDeg;
  }
  void get_vec3(const std::string& key, std::array<double, 3>& out) {
    const YAML::Node v = child(key);
    if (!v) return;
    if (!v.IsSequence() || v.size() != 3) error(v, path_ + "." + key, "expected [x, y, z]");
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        out[i] = v[i].as<double>();
      } catch (const YAML::Exception&) {
        error(v, path_ + "." + key, "expected three numbers");
      }
    }
  }
  /// Reports the first key that no reader asked for (a typo would otherwise be silently ignored).
  void finish() const {
    if (!node_) return;
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      // yaml-cpp keeps both entries of a repeated key and lookups see the first only.
      if (!seen.insert(key).second)
        error(kv.first, path_ + "." + key, "duplicate key; keep one (the earlier one would win)");
      if (used_.count(key) == 0) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        error(kv.first, path_ + "." + key, "unknown key (known here: " + known + ")");
      }
    }
  }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
};

void read_gains(Section& s, PidGainsTicks& g) {
  s.get("p", g.p, "an integer 0..16383");
  s.get("i", g.i, "an integer 0..16383");
  s.get("d", g.d, "an integer 0..16383");
}

void check(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("sim config: " + field + ": " + what);
}

void check_gains(const PidGainsTicks& g, const std::string& field) {
  for (const int v : {g.p, g.i, g.d}) {
    check(v >= 0 && v <= 16383, field, "gains must be in 0..16383 (control-table units)");
  }
}

}  // namespace

const char* to_string(Solver s) noexcept {
  return s == Solver::quickstep ? "quickstep" : "dworldstep";
}
const char* to_string(Actuation a) noexcept {
  return a == Actuation::implicit_motor ? "implicit_motor" : "explicit_torque";
}

const char* to_string(ConstraintOrder o) noexcept {
  return o == ConstraintOrder::fixed ? "fixed" : "random";
}

void SimConfig::validate() const {
  const auto& p = physics;
  check(p.step_s >= 1e-5 && p.step_s <= 0.01, "physics.step_s", "must be in [1e-5, 0.01] s");
  check(p.iterations >= 1 && p.iterations <= 1000, "physics.iterations", "must be in 1..1000");
  check(p.sor > 0.0 && p.sor < 2.0, "physics.sor", "must be in (0, 2)");
  check(p.gravity_m_s2 >= 0.0 && p.gravity_m_s2 < 100.0, "physics.gravity_m_s2",
        "must be in [0, 100) (magnitude, pointing down)");
  check(p.erp > 0.0 && p.erp <= 1.0, "physics.erp", "must be in (0, 1]");
  check(p.cfm >= 0.0 && p.cfm < 1.0, "physics.cfm", "must be in [0, 1)");
  const auto& c = contact;
  check(c.surface_layer_m >= 0.0 && c.surface_layer_m < 0.05, "contact.surface_layer_m",
        "must be in [0, 0.05) m");
  check(c.max_correcting_vel_m_s > 0.0, "contact.max_correcting_vel_m_s", "must be positive");
  check(c.stiffness_n_m > 0.0, "contact.stiffness_n_m", "must be positive");
  check(c.damping_n_s_m >= 0.0, "contact.damping_n_s_m", "must be >= 0");
  check(c.friction_mu >= 0.0, "contact.friction_mu", "must be >= 0");
  check(c.max_per_geom >= 1 && c.max_per_geom <= 16, "contact.max_per_geom", "must be in 1..16");
  const auto& s = servo;
  check_gains(s.gains, "servo.gains");
  for (const auto& [name, g] : s.joint_gains) check_gains(g, "servo.joint_gains." + name);
  for (const auto& [name, g] : s.model_gains) check_gains(g, "servo.model_gains." + name);
  check(s.pwm_limit > 0 && s.pwm_limit <= 885, "servo.pwm_limit", "must be in 1..885");
  check(s.velocity_limit_rad_s >= 0.0, "servo.velocity_limit_rpm", "must be >= 0 (0: none)");
  check(s.backlash_rad >= 0.0 && s.backlash_rad < 0.1, "servo.backlash_deg",
        "must be in [0, 5.7) deg");
  check(s.command_delay_cycles == 0 || s.command_delay_cycles == 1, "servo.command_delay_cycles",
        "must be 0 or 1");
  check(s.thermal_resistance_k_w > 0.0, "servo.thermal_resistance_k_w", "must be positive");
  check(s.thermal_time_constant_s > 0.0, "servo.thermal_time_constant_s", "must be positive");
  check(s.temperature_limit_c > s.ambient_temperature_c, "servo.temperature_limit_c",
        "must be above the ambient temperature");
  check(s.supply_resistance_ohm >= 0.0, "servo.supply_resistance_ohm", "must be >= 0");
  const auto& i = imu;
  check(i.rate_hz > 0.0 && i.rate_hz <= 10000.0, "imu.rate_hz", "must be in (0, 10000] Hz");
  check(i.gyro_noise_density_rad_s_rthz >= 0.0, "imu.gyro_noise_density_rad_s_rthz",
        "must be >= 0");
  check(i.acc_noise_density_m_s2_rthz >= 0.0, "imu.acc_noise_density_m_s2_rthz", "must be >= 0");
  check(i.gyro_range_rad_s > 0.0, "imu.gyro_range_rad_s", "must be positive");
  check(i.acc_range_m_s2 > 0.0, "imu.acc_range_m_s2", "must be positive");
  check(magnetometer.strength_au > 0.0, "magnetometer.strength_au", "must be positive");
  check(std::abs(magnetometer.inclination_rad) <= std::numbers::pi / 2,
        "magnetometer.inclination_deg", "must be in [-90, 90] deg");
  check(magnetometer.noise_std_au >= 0.0, "magnetometer.noise_std_au", "must be >= 0");
  check(fall.tilt_threshold_rad > 0.0 && fall.tilt_threshold_rad < std::numbers::pi,
        "fall.tilt_threshold_deg", "must be in (0, 180) deg");
  check(fall.min_height_fraction >= 0.0 && fall.min_height_fraction <= 0.95,
        "fall.min_height_fraction", "must be in [0, 0.95] (0: off)");
}

SimConfig parse_sim_config(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source_name + ":" + std::to_string(e.mark.line + 1) +
                                ": not valid YAML: " + e.msg);
  }
  SimConfig cfg;
  Section top(root, "sim", source_name);
  {
    Section s(top.child("physics"), "physics", source_name);
    auto& p = cfg.physics;
    s.get("step_s", p.step_s, "a number (seconds)");
    std::string solver = to_string(p.solver);
    s.get("solver", solver, "quickstep or dworldstep");
    if (solver == "quickstep") {
      p.solver = Solver::quickstep;
    } else if (solver == "dworldstep") {
      p.solver = Solver::dworldstep;
    } else {
      s.error(s.child("solver"), "physics.solver", "'" + solver + "': use quickstep or dworldstep");
    }
    s.get("iterations", p.iterations, "an integer");
    s.get("sor", p.sor, "a number");
    s.get("gravity_m_s2", p.gravity_m_s2, "a number");
    s.get("erp", p.erp, "a number");
    s.get("cfm", p.cfm, "a number");
    std::string act = to_string(p.actuation);
    s.get("actuation", act, "implicit_motor or explicit_torque");
    if (act == "implicit_motor") {
      p.actuation = Actuation::implicit_motor;
    } else if (act == "explicit_torque") {
      p.actuation = Actuation::explicit_torque;
    } else {
      s.error(s.child("actuation"), "physics.actuation",
              "'" + act + "': use implicit_motor or explicit_torque");
    }
    std::string order = to_string(p.constraint_order);
    s.get("constraint_order", order, "random or fixed");
    if (order == "random") {
      p.constraint_order = ConstraintOrder::random;
    } else if (order == "fixed") {
      p.constraint_order = ConstraintOrder::fixed;
    } else {
      s.error(s.child("constraint_order"), "physics.constraint_order",
              "'" + order + "': use random or fixed");
    }
    s.finish();
  }
  {
    Section s(top.child("contact"), "contact", source_name);
    auto& c = cfg.contact;
    s.get("surface_layer_m", c.surface_layer_m, "a number (m)");
    s.get("max_correcting_vel_m_s", c.max_correcting_vel_m_s, "a number (m/s)");
    s.get("stiffness_n_m", c.stiffness_n_m, "a number (N/m)");
    s.get("damping_n_s_m", c.damping_n_s_m, "a number (N*s/m)");
    s.get("friction_mu", c.friction_mu, "a number");
    s.get("max_per_geom", c.max_per_geom, "an integer");
    s.get("feet_collide", c.feet_collide, "true or false");
    s.finish();
  }
  {
    Section s(top.child("servo"), "servo", source_name);
    auto& v = cfg.servo;
    s.get("position_p_gain", v.gains.p, "an integer 0..16383");
    s.get("position_i_gain", v.gains.i, "an integer 0..16383");
    s.get("position_d_gain", v.gains.d, "an integer 0..16383");
    const YAML::Node mg = s.child("model_gains");
    if (mg) {
      if (!mg.IsMap()) s.error(mg, "servo.model_gains", "must map servo models to {p, i, d}");
      for (const auto& kv : mg) {
        const auto name = kv.first.as<std::string>();
        PidGainsTicks g = v.gains;
        Section ms(kv.second, "servo.model_gains." + name, source_name);
        read_gains(ms, g);
        ms.finish();
        v.model_gains.emplace_back(name, g);
      }
    }
    const YAML::Node jg = s.child("joint_gains");
    if (jg) {
      if (!jg.IsMap()) s.error(jg, "servo.joint_gains", "must map joint names to {p, i, d}");
      for (const auto& kv : jg) {
        const auto name = kv.first.as<std::string>();
        PidGainsTicks g = v.gains;
        Section js(kv.second, "servo.joint_gains." + name, source_name);
        read_gains(js, g);
        js.finish();
        v.joint_gains.emplace_back(name, g);
      }
    }
    s.get("pwm_limit", v.pwm_limit, "an integer 1..885");
    s.get("reflected_inertia", v.reflected_inertia, "true or false");
    double rpm = v.velocity_limit_rad_s * 60.0 / (2.0 * std::numbers::pi);
    s.get("velocity_limit_rpm", rpm, "a number (rpm, 0 = none)");
    v.velocity_limit_rad_s = rpm * 2.0 * std::numbers::pi / 60.0;
    s.get_deg("backlash_deg", v.backlash_rad);
    s.get("command_delay_cycles", v.command_delay_cycles, "0 or 1");
    s.get("ambient_temperature_c", v.ambient_temperature_c, "a number (degC)");
    s.get("thermal_resistance_k_w", v.thermal_resistance_k_w, "a number (K/W)");
    s.get("thermal_time_constant_s", v.thermal_time_constant_s, "a number (s)");
    s.get("temperature_limit_c", v.temperature_limit_c, "a number (degC)");
    s.get("supply_resistance_ohm", v.supply_resistance_ohm, "a number (ohm)");
    s.finish();
  }
  {
    Section s(top.child("imu"), "imu", source_name);
    auto& i = cfg.imu;
    s.get("rate_hz", i.rate_hz, "a number (Hz)");
    s.get("gyro_noise_density_rad_s_rthz", i.gyro_noise_density_rad_s_rthz, "a number");
    s.get_vec3("gyro_bias_rad_s", i.gyro_bias_rad_s);
    s.get("gyro_range_rad_s", i.gyro_range_rad_s, "a number (rad/s)");
    s.get("acc_noise_density_m_s2_rthz", i.acc_noise_density_m_s2_rthz, "a number");
    s.get_vec3("acc_bias_m_s2", i.acc_bias_m_s2);
    s.get("acc_range_m_s2", i.acc_range_m_s2, "a number (m/s^2)");
    s.get("quantize", i.quantize, "true or false");
    s.finish();
  }
  {
    Section s(top.child("magnetometer"), "magnetometer", source_name);
    auto& m = cfg.magnetometer;
    s.get_deg("north_heading_deg", m.north_heading_rad);
    s.get_deg("inclination_deg", m.inclination_rad);
    s.get("strength_au", m.strength_au, "a number (a.u.)");
    s.get("noise_std_au", m.noise_std_au, "a number (a.u.)");
    s.finish();
  }
  {
    Section s(top.child("fall"), "fall", source_name);
    s.get_deg("tilt_threshold_deg", cfg.fall.tilt_threshold_rad);
    s.get("non_foot_contact_is_fall", cfg.fall.non_foot_contact_is_fall, "true or false");
    s.get("min_height_fraction", cfg.fall.min_height_fraction, "a number in [0, 0.95]");
    s.finish();
  }
  top.get("noise", cfg.noise, "true or false");
  top.get("seed", cfg.seed, "a non-negative integer");
  top.finish();
  try {
    cfg.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": " + e.what());
  }
  return cfg;
}

SimConfig load_sim_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument(path + ": cannot open sim config (pass --sim-config PATH)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_sim_config(ss.str(), path);
}

}  // namespace capstep::sim
