// Parsing and validation of config/actuation.yaml with yaml-cpp, in the manner of robot_config.cpp:
// every error names the file, the line (yaml-cpp marks are 0-based; we print 1-based), the key
// path, what is wrong and the fix.
#include "control/actuation/actuation_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {

using Ctx = YamlContext;

// Reads the keys present in `n` into `j` (for a servo model all are required; for a joint each is
// an override).
void read_settings(const Ctx& c, const YAML::Node& n, const std::string& path, double supply_v,
                   JointActuation& j) {
  if (const YAML::Node v = n["position_p_gain"]) {
    // Position P Gain, addr 84: 0..16383; 0 would leave the servo limp at every stiffness.
    j.position_p_gain = get_double(c, v, yaml_join(path, "position_p_gain"), 1.0, 16383.0);
    if (j.position_p_gain != std::round(j.position_p_gain)) {
      c.fail(v, yaml_join(path, "position_p_gain"), "not a whole number",
             "the control table holds an integer gain (addr 84)");
    }
  }
  if (const YAML::Node v = n["stall_current_a"]) {
    // Given at 12 V; the stall current scales with the supply (I = V / R).
    j.stall_current_a =
        get_double(c, v, yaml_join(path, "stall_current_a"), 0.1, 20.0) * supply_v / 12.0;
  }
  const char* roles[kActuationRoles] = {"stand", "stance", "swing", "double_support"};
  for (std::size_t r = 0; r < kActuationRoles; ++r) {
    if (const YAML::Node v = n[roles[r]]) {
      j.stiffness[r] = get_double(c, v, yaml_join(path, roles[r]), 0.0, 1.0);
    }
  }
  if (const YAML::Node v = n["feed_forward"]) {
    j.feed_forward = get_bool(c, v, yaml_join(path, "feed_forward"));
  }
}

}  // namespace

ActuationConfig parse_actuation_config(const std::string& yaml_text, const std::string& name,
                                       const RobotModel& model) {
  const std::string example = "config/actuation.yaml";
  const Ctx c{name, example};
  const YAML::Node root = load_yaml_text(c, yaml_text);
  check_keys(c, root, "",
             {"mode", "gravity_scale", "limp_stiffness_below", "goal_current_margin_nm",
              "single_support_share", "servo_models", "joints"},
             {"stance_stiff_within_m"});
  ActuationConfig cfg;
  const YAML::Node mode = root["mode"];
  const std::string mode_text = mode.IsScalar() ? mode.Scalar() : "";
  if (mode_text == "position_substitution") {
    cfg.mode = ActuationMode::position_substitution;
  } else if (mode_text == "goal_current") {
    cfg.mode = ActuationMode::goal_current;
  } else {
    c.fail(mode, "mode", "unknown mode '" + mode_text + "'",
           "use position_substitution or goal_current");
  }
  cfg.gravity_scale = get_double(c, root["gravity_scale"], "gravity_scale", 0.0, 1.5);
  cfg.limp_stiffness_below =
      get_double(c, root["limp_stiffness_below"], "limp_stiffness_below", 0.0, 0.5);
  cfg.goal_current_margin_nm =
      get_double(c, root["goal_current_margin_nm"], "goal_current_margin_nm", 0.0, 20.0);
  cfg.single_support_share =
      get_double(c, root["single_support_share"], "single_support_share", 0.5, 1.0);
  if (cfg.single_support_share == 0.5) {
    c.fail(root["single_support_share"], "single_support_share", "0.5 leaves no double support",
           "use a value in (0.5, 1], e.g. 0.9");
  }
  if (root["stance_stiff_within_m"].IsDefined())
    cfg.stance_stiff_within_m =
        get_double(c, root["stance_stiff_within_m"], "stance_stiff_within_m", 0.0, 0.5);
  const double supply_v = model.config().supply_voltage_v;

  // Per servo model: every model the robot uses must be listed, with every key.
  const YAML::Node models = root["servo_models"];
  if (!models.IsMap()) {
    c.fail(models, "servo_models", "expected a mapping", "write `MX-106-2.0: {...}` per model");
  }
  std::array<JointActuation, kServoModels> per_model{};
  std::array<bool, kServoModels> have_model{};
  for (const auto& kv : models) {
    const std::string model_name = kv.first.as<std::string>();
    const std::string path = "servo_models." + model_name;
    int index = -1;
    for (auto m : {ServoModel::mx106_2, ServoModel::mx64_2, ServoModel::mx28_2,
                   ServoModel::xm540_w270}) {
      if (model_name == servo_model_name(m)) index = static_cast<int>(m);
    }
    if (index < 0) {
      c.fail(kv.first, path, "unknown servo model", "use MX-106-2.0, MX-64-2.0, MX-28-2.0 or XM540-W270");
    }
    check_keys(c, kv.second, path,
               {"position_p_gain", "stall_current_a", "stand", "stance", "swing", "double_support",
                "feed_forward"});
    read_settings(c, kv.second, path, supply_v, per_model[static_cast<std::size_t>(index)]);
    have_model[static_cast<std::size_t>(index)] = true;
  }
  cfg.dof = model.dof();
  for (std::size_t j = 0; j < model.dof(); ++j) {
    const auto m = static_cast<std::size_t>(model.joint(j).servo.model);
    if (!have_model[m]) {
      c.fail(models, std::string("servo_models.") + servo_model_name(model.joint(j).servo.model),
             "missing (joint '" + model.joint(j).name + "' uses it)",
             "add its position_p_gain, stall_current_a, stand, stance, swing, double_support and "
             "feed_forward");
    }
    cfg.joints[j] = per_model[m];
  }

  // Per joint by name: overrides.
  const YAML::Node joints = root["joints"];
  if (!joints.IsMap() && !(joints.IsSequence() && joints.size() == 0)) {
    c.fail(joints, "joints", "expected a mapping", "write `joint_name: {stance: 0.5}` or `{}`");
  }
  std::set<std::string> seen;
  if (joints.IsMap()) {
    for (const auto& kv : joints) {
      const std::string joint_name = kv.first.as<std::string>();
      const std::string path = "joints." + joint_name;
      const int j = model.find_joint(joint_name);
      if (j < 0 || static_cast<std::size_t>(j) >= model.dof()) {
        c.fail(kv.first, path, "no actuated joint of that name in the model",
               "use a joint name from config/robot.yaml");
      }
      if (!seen.insert(joint_name).second) {
        c.fail(kv.first, path, "listed twice", "list each joint once");
      }
      check_keys(
          c, kv.second, path, {},
          {"position_p_gain", "stall_current_a", "stand", "stance", "swing", "double_support",
           "feed_forward"});
      if (kv.second.size() == 0) {
        c.fail(kv.second, path, "no settings", "override at least one key or remove the entry");
      }
      read_settings(c, kv.second, path, supply_v, cfg.joints[static_cast<std::size_t>(j)]);
    }
  }
  return cfg;
}

ActuationConfig load_actuation_config(const std::string& path, const RobotModel& model) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot read the actuation config; check the path " +
                             "(the shipped one is config/actuation.yaml)");
  }
  std::ostringstream s;
  s << in.rdbuf();
  return parse_actuation_config(s.str(), path, model);
}

ActuationConfig neutral_actuation_config(const RobotModel& model) {
  ActuationConfig cfg;
  cfg.gravity_scale = 0.0;
  cfg.dof = model.dof();
  for (std::size_t j = 0; j < model.dof(); ++j) {
    JointActuation& a = cfg.joints[j];
    a.stiffness = {1.0, 1.0, 1.0, 1.0};
    a.feed_forward = false;
  }
  return cfg;
}

}  // namespace capstep::control
