// Parsing and validation of config/robot.yaml with yaml-cpp. Every error names the file, the line
// (yaml-cpp marks are 0-based; we print 1-based), the key path, what is wrong and the fix.
#include "control/model/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <numbers>
#include <string_view>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRpmToRadS = 2.0 * std::numbers::pi / 60.0;

using Ctx = YamlContext;

int get_int(const Ctx& c, const YAML::Node& n, const std::string& path, int lo, int hi) {
  long v = 0;
  try {
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    c.fail(n, path, "expected an integer", "write a whole number");
  }
  if (v < lo || v > hi) {
    c.fail(n, path, "value " + std::to_string(v) + " out of range",
           "use an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

std::string get_string(const Ctx& c, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) c.fail(n, path, "expected a string", "write a name");
  return n.as<std::string>();
}

Eigen::Vector3d get_vec3(const Ctx& c, const YAML::Node& n, const std::string& path, double lo,
                         double hi) {
  if (!n.IsSequence() || n.size() != 3) c.fail(n, path, "expected 3 numbers", "write `[x, y, z]`");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<Eigen::Index>(i)] = get_double(c, n[i], path + "[" + std::to_string(i) + "]", lo, hi);
  }
  return v;
}

ServoModel get_model(const Ctx& c, const YAML::Node& n, const std::string& path) {
  const auto s = get_string(c, n, path);
  for (auto m : {ServoModel::mx106_2, ServoModel::mx64_2, ServoModel::mx28_2,
                 ServoModel::xm540_w270}) {
    if (s == servo_model_name(m)) return m;
  }
  c.fail(n, path, "unknown servo model '" + s + "'", "use MX-106-2.0, MX-64-2.0, MX-28-2.0 or XM540-W270");
}

SensorConfig get_sensor(const Ctx& c, const YAML::Node& n, const std::string& path,
                        std::initializer_list<std::string_view> extra) {
  std::vector<std::string_view> req{"link", "rpy_deg"};
  req.insert(req.end(), extra.begin(), extra.end());
  // check_keys takes initializer lists; validate by hand for the extended set.
  if (!n.IsMap()) c.fail(n, path, "expected a mapping", "write `link:` and `rpy_deg:`");
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (std::find(req.begin(), req.end(), key) == req.end()) {
      std::string allowed;
      for (auto k : req) allowed += std::string(allowed.empty() ? "" : ", ") + std::string(k);
      c.fail(kv.first, path + "." + key, "unknown key", "remove it or use one of: " + allowed);
    }
  }
  for (auto k : req) {
    if (!n[std::string(k)]) c.fail(n, path + "." + std::string(k), "missing key", "add it");
  }
  SensorConfig s;
  s.link = get_string(c, n["link"], path + ".link");
  s.line = n["link"].Mark().line + 1;
  s.rpy_rad = get_vec3(c, n["rpy_deg"], path + ".rpy_deg", -360.0, 360.0) * kDegToRad;
  return s;
}

}  // namespace

std::uint16_t dynamixel_model_number(ServoModel m) noexcept {
  switch (m) {
    case ServoModel::mx106_2: return 321;
    case ServoModel::mx64_2: return 311;
    case ServoModel::mx28_2: return 30;
    case ServoModel::xm540_w270: return 1120;
  }
  return 0;
}

const char* servo_model_name(ServoModel m) noexcept {
  switch (m) {
    case ServoModel::mx106_2: return "MX-106-2.0";
    case ServoModel::mx64_2: return "MX-64-2.0";
    case ServoModel::mx28_2: return "MX-28-2.0";
    case ServoModel::xm540_w270: return "XM540-W270";
  }
  return "?";
}

ServoRating servo_rating(ServoModel m, double supply_v) noexcept {
  // ROBOTIS e-manual, MX series (2.0) and XM540-W270: stall torque (N m) and no-load speed
  // (rev/min) at 11.1, 12 and 14.8 V.
  struct Row {
    double torque[3];
    double rpm[3];
  };
  static constexpr double kVolts[3] = {11.1, 12.0, 14.8};
  static constexpr Row kMx106{{8.0, 8.4, 10.0}, {41.0, 45.0, 55.0}};
  static constexpr Row kMx64{{5.5, 6.0, 7.3}, {58.0, 63.0, 78.0}};
  static constexpr Row kMx28{{2.3, 2.5, 3.1}, {50.0, 55.0, 67.0}};
  static constexpr Row kXm540W270{{10.0, 10.6, 12.9}, {28.0, 30.0, 37.0}};
  const Row& r = m == ServoModel::mx106_2  ? kMx106
                 : m == ServoModel::mx64_2 ? kMx64
                 : m == ServoModel::mx28_2 ? kMx28
                                           : kXm540W270;
  const int seg = supply_v <= kVolts[1] ? 0 : 1;
  const double t = std::clamp((supply_v - kVolts[seg]) / (kVolts[seg + 1] - kVolts[seg]), 0.0, 1.0);
  return {r.torque[seg] + t * (r.torque[seg + 1] - r.torque[seg]),
          (r.rpm[seg] + t * (r.rpm[seg + 1] - r.rpm[seg])) * kRpmToRadS};
}

RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& name) {
  const std::string example = "config/robot.yaml";
  const Ctx c{name, example};
  const YAML::Node root = load_yaml_text(c, yaml_text);
  check_keys(c, root, "",
             {"servo_rate_hz", "supply_voltage_v", "joints", "standing_pose_deg", "imu", "compass",
              "soles", "estimator", "kinematics"},
             {"thermal", "faults", "mesh_search_path"});
  RobotConfig cfg;
  cfg.servo_rate_hz = get_double(c, root["servo_rate_hz"], "servo_rate_hz", 10.0, 4000.0);
  cfg.supply_voltage_v = get_double(c, root["supply_voltage_v"], "supply_voltage_v", 11.1, 14.8);

  const YAML::Node joints = root["joints"];
  if (!joints.IsSequence() || joints.size() == 0) {
    c.fail(joints, "joints", "expected a non-empty list", "list one entry per actuated joint");
  }
  std::set<std::string> names;
  std::set<int> ids;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const YAML::Node j = joints[i];
    const std::string path = "joints[" + std::to_string(i) + "]";
    check_keys(c, j, path, {"name", "model", "servos"}, {"limits_deg"});
    JointConfig jc;
    jc.name = get_string(c, j["name"], path + ".name");
    jc.line = j.Mark().line + 1;
    if (!names.insert(jc.name).second) {
      c.fail(j["name"], path + ".name", "joint '" + jc.name + "' listed twice", "list it once");
    }
    jc.model = get_model(c, j["model"], path + ".model");
    const YAML::Node servos = j["servos"];
    if (!servos.IsSequence() || servos.size() == 0 || servos.size() > kMaxServosPerJoint) {
      c.fail(servos, path + ".servos", "expected a list of 1 or 2 servos",
             "give one `{id, direction, zero_offset_deg}` per servo (two for a parallel pair)");
    }
    for (std::size_t k = 0; k < servos.size(); ++k) {
      const std::string sp = path + ".servos[" + std::to_string(k) + "]";
      check_keys(c, servos[k], sp, {"id", "direction", "zero_offset_deg"});
      ServoConfig sc;
      sc.id = get_int(c, servos[k]["id"], sp + ".id", 0, 252);
      if (!ids.insert(sc.id).second) {
        c.fail(servos[k]["id"], sp + ".id", "servo ID " + std::to_string(sc.id) + " used twice",
               "give every servo a unique ID");
      }
      sc.direction = get_int(c, servos[k]["direction"], sp + ".direction", -1, 1);
      if (sc.direction == 0) {
        c.fail(servos[k]["direction"], sp + ".direction", "direction 0", "use 1 or -1");
      }
      sc.zero_offset_rad =
          get_double(c, servos[k]["zero_offset_deg"], sp + ".zero_offset_deg", -180.0, 180.0) *
          kDegToRad;
      jc.servos.push_back(sc);
    }
    if (const YAML::Node lim = j["limits_deg"]) {
      const std::string lp = path + ".limits_deg";
      if (!lim.IsSequence() || lim.size() != 2) {
        c.fail(lim, lp, "expected 2 numbers", "write `limits_deg: [lower, upper]` in degrees");
      }
      jc.has_limits = true;
      jc.limits_line = lim.Mark().line + 1;
      jc.lower_rad = get_double(c, lim[0], lp + "[0]", -360.0, 360.0) * kDegToRad;
      jc.upper_rad = get_double(c, lim[1], lp + "[1]", -360.0, 360.0) * kDegToRad;
      if (!(jc.lower_rad < jc.upper_rad)) {
        c.fail(lim, lp, "lower limit >= upper limit", "write `[lower, upper]` with lower < upper");
      }
    }
    cfg.joints.push_back(std::move(jc));
  }

  const YAML::Node pose = root["standing_pose_deg"];
  if (!pose.IsMap()) c.fail(pose, "standing_pose_deg", "expected a mapping", "write `joint: deg`");
  for (const auto& kv : pose) {
    const auto jn = kv.first.as<std::string>();
    if (!names.count(jn)) {
      c.fail(kv.first, "standing_pose_deg." + jn, "joint not listed under `joints`",
             "use a joint name from the `joints` list");
    }
    cfg.standing_pose_lines.push_back(kv.first.Mark().line + 1);
    cfg.standing_pose_rad.emplace_back(
        jn, get_double(c, kv.second, "standing_pose_deg." + jn, -180.0, 180.0) * kDegToRad);
  }

  cfg.imu = get_sensor(c, root["imu"], "imu", {});
  const YAML::Node comp = root["compass"];
  cfg.compass = get_sensor(c, comp, "compass", {"declination_deg", "hard_iron"});
  cfg.estimator.declination_rad =
      get_double(c, comp["declination_deg"], "compass.declination_deg", -180.0, 180.0) * kDegToRad;
  cfg.estimator.hard_iron = get_vec3(c, comp["hard_iron"], "compass.hard_iron", -1e6, 1e6);
  const YAML::Node soles = root["soles"];
  check_keys(c, soles, "soles", {"left", "right"});
  cfg.soles.left = get_string(c, soles["left"], "soles.left");
  cfg.soles.right = get_string(c, soles["right"], "soles.right");
  cfg.soles.line_left = soles["left"].Mark().line + 1;
  cfg.soles.line_right = soles["right"].Mark().line + 1;

  if (const YAML::Node msp = root["mesh_search_path"]) {
    if (!msp.IsSequence()) {
      c.fail(msp, "mesh_search_path", "expected a list of folders",
             "write `mesh_search_path: [folder, ...]` (relative to this file or absolute)");
    }
    cfg.mesh_search_path_line = msp.Mark().line + 1;
    for (std::size_t i = 0; i < msp.size(); ++i) {
      cfg.mesh_search_path.push_back(
          get_string(c, msp[i], "mesh_search_path[" + std::to_string(i) + "]"));
    }
  }

  const YAML::Node est = root["estimator"];
  check_keys(c, est, "estimator",
             {"kp_acc", "ki_acc", "kp_acc_stepping", "ki_acc_stepping", "acc_gate_m_s2", "kp_mag",
              "ki_mag", "mag_gate", "bias_limit_rad_s"});
  auto& e = cfg.estimator;
  e.kp_acc = get_double(c, est["kp_acc"], "estimator.kp_acc", 0.0, 100.0);
  e.ki_acc = get_double(c, est["ki_acc"], "estimator.ki_acc", 0.0, 10.0);
  e.kp_acc_stepping = get_double(c, est["kp_acc_stepping"], "estimator.kp_acc_stepping", 0.0, 100.0);
  e.ki_acc_stepping = get_double(c, est["ki_acc_stepping"], "estimator.ki_acc_stepping", 0.0, 10.0);
  e.acc_gate_m_s2 = get_double(c, est["acc_gate_m_s2"], "estimator.acc_gate_m_s2", 0.01, 100.0);
  e.kp_mag = get_double(c, est["kp_mag"], "estimator.kp_mag", 0.0, 100.0);
  e.ki_mag = get_double(c, est["ki_mag"], "estimator.ki_mag", 0.0, 10.0);
  e.mag_gate = get_double(c, est["mag_gate"], "estimator.mag_gate", 0.01, 10.0);
  e.bias_limit_rad_s = get_double(c, est["bias_limit_rad_s"], "estimator.bias_limit_rad_s", 0.0, 1.0);

  const YAML::Node kin = root["kinematics"];
  check_keys(c, kin, "kinematics", {"support_hysteresis_m", "com_vel_filter_tau_s"});
  cfg.kinematics.support_hysteresis_m =
      get_double(c, kin["support_hysteresis_m"], "kinematics.support_hysteresis_m", 0.0, 0.1);
  cfg.kinematics.com_vel_filter_tau_s =
      get_double(c, kin["com_vel_filter_tau_s"], "kinematics.com_vel_filter_tau_s", 0.0, 1.0);

  if (const YAML::Node th = root["thermal"]) {
    check_keys(c, th, "thermal", {"stop_walking_c", "resume_walking_c"});
    cfg.thermal.stop_walking_c =
        get_double(c, th["stop_walking_c"], "thermal.stop_walking_c", 30.0, 150.0);
    cfg.thermal.resume_walking_c =
        get_double(c, th["resume_walking_c"], "thermal.resume_walking_c", 0.0, 150.0);
    if (!(cfg.thermal.resume_walking_c < cfg.thermal.stop_walking_c)) {
      c.fail(th["resume_walking_c"], "thermal.resume_walking_c", "must be below stop_walking_c",
             "set it some degrees lower, e.g. 10 C below");
    }
  }
  if (const YAML::Node f = root["faults"]) {
    check_keys(c, f, "faults",
               {"joint_silent_stop_s", "imu_silent_stop_s", "supply_warn_v", "supply_stop_v",
                "supply_debounce_s", "temperature_warn_c"});
    FaultParams& p = cfg.faults;
    p.joint_silent_stop_s =
        get_double(c, f["joint_silent_stop_s"], "faults.joint_silent_stop_s", 0.001, 1.0);
    p.imu_silent_stop_s = get_double(c, f["imu_silent_stop_s"], "faults.imu_silent_stop_s", 0.001, 1.0);
    p.supply_warn_v = get_double(c, f["supply_warn_v"], "faults.supply_warn_v", 0.0, 30.0);
    p.supply_stop_v = get_double(c, f["supply_stop_v"], "faults.supply_stop_v", 0.0, 30.0);
    p.supply_debounce_s = get_double(c, f["supply_debounce_s"], "faults.supply_debounce_s", 0.0, 10.0);
    p.temperature_warn_c =
        get_double(c, f["temperature_warn_c"], "faults.temperature_warn_c", 20.0, 150.0);
    if (!(p.supply_stop_v < p.supply_warn_v)) {
      c.fail(f["supply_stop_v"], "faults.supply_stop_v", "must be below supply_warn_v",
             "warn before stopping, e.g. warn at 10.8 V and stop at 9.9 V on a 3S LiPo");
    }
  }
  return cfg;
}

}  // namespace capstep::control
