#include "control/motion/motion_file.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {

const std::string kExample = "motions/stand_up.yaml";
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The joint index of a key of a `joint: value` mapping, or a load error.
std::size_t joint_of(const YamlContext& c, const RobotModel& model, const YAML::Node& key,
                     const std::string& path) {
  const auto name = key.as<std::string>();
  const int j = model.find_joint(name);
  if (j < 0 || static_cast<std::size_t>(j) >= model.dof()) {
    c.fail(key, path, "the model has no actuated joint '" + name + "'",
           "use a joint name of config/robot.yaml (`joints:`)");
  }
  return static_cast<std::size_t>(j);
}

/// The keys of a `joint: value` mapping, each once.
void check_joint_map(const YamlContext& c, const YAML::Node& map, const std::string& path) {
  if (!map.IsMap()) c.fail(map, path, "expected a mapping", "write `joint_name: value` pairs");
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const auto key = kv.first.as<std::string>();
    if (!seen.insert(key).second)
      c.fail(kv.first, yaml_join(path, key), "duplicate key", "keep one `" + key + ":`");
  }
}

void read_bounds(const YamlContext& c, const RobotModel& model, const YAML::Node& b, Motion& m) {
  check_keys(c, b, "bounds", {}, {"all", "joints"});
  auto read_pair = [&](const YAML::Node& n, const std::string& path, std::size_t j0,
                       std::size_t j1) {
    check_keys(c, n, path, {}, {"velocity_rad_s", "acceleration_rad_s2"});
    for (std::size_t j = j0; j < j1; ++j) {
      if (n["velocity_rad_s"]) {
        const double limit = model.joint(j).velocity_rad_s;
        m.max_velocity_rad_s[j] = get_double(c, n["velocity_rad_s"], path + ".velocity_rad_s", 1e-3,
                                             limit > 0.0 ? limit : 1e3);
      }
      if (n["acceleration_rad_s2"]) {
        m.max_acceleration_rad_s2[j] =
            get_double(c, n["acceleration_rad_s2"], path + ".acceleration_rad_s2", 1e-3, 1e4);
      }
    }
  };
  if (b["all"]) read_pair(b["all"], "bounds.all", 0, m.dof);
  if (b["joints"]) {
    check_joint_map(c, b["joints"], "bounds.joints");
    for (const auto& kv : b["joints"]) {
      const std::string path = yaml_join("bounds.joints", kv.first.as<std::string>());
      const std::size_t j = joint_of(c, model, kv.first, path);
      read_pair(kv.second, path, j, j + 1);
    }
  }
}

void read_stiffness(const YamlContext& c, const RobotModel& model, const YAML::Node& n,
                    const std::string& path, std::size_t dof, Keyframe& k) {
  if (n.IsScalar()) {
    const double s = get_double(c, n, path, 0.0, 1.0);
    for (std::size_t j = 0; j < dof; ++j) k.stiffness[j] = s, k.sets_stiffness[j] = true;
    return;
  }
  check_joint_map(c, n, path);
  if (n["all"]) {
    const double s = get_double(c, n["all"], path + ".all", 0.0, 1.0);
    for (std::size_t j = 0; j < dof; ++j) k.stiffness[j] = s, k.sets_stiffness[j] = true;
  }
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (key == "all") continue;
    const std::string p = yaml_join(path, key);
    const std::size_t j = joint_of(c, model, kv.first, p);
    k.stiffness[j] = get_double(c, kv.second, p, 0.0, 1.0);
    k.sets_stiffness[j] = true;
  }
}

Keyframe read_keyframe(const YamlContext& c, const RobotModel& model, const YAML::Node& n,
                       const std::string& path, std::size_t dof) {
  check_keys(c, n, path, {"joints_deg"}, {"duration_s", "fastest", "hold_s", "stiffness"});
  Keyframe k;
  k.line = n.Mark().line + 1;
  const bool has_duration = static_cast<bool>(n["duration_s"]);
  const bool fastest = n["fastest"] && get_bool(c, n["fastest"], path + ".fastest");
  if (has_duration == fastest) {
    c.fail(n, path, has_duration ? "both duration_s and fastest: true" : "no timing",
           "give either `duration_s: <s>` or `fastest: true` (as fast as the bounds allow)");
  }
  if (has_duration) k.duration_s = get_double(c, n["duration_s"], path + ".duration_s", 0.01, 60.0);
  if (n["hold_s"]) k.hold_s = get_double(c, n["hold_s"], path + ".hold_s", 0.0, 60.0);
  if (n["stiffness"]) read_stiffness(c, model, n["stiffness"], path + ".stiffness", dof, k);
  const YAML::Node q = n["joints_deg"];
  if (q.IsMap() && q.size() == 0 && !n["hold_s"] && !n["stiffness"]) {
    c.fail(q, path + ".joints_deg", "the keyframe changes nothing",
           "set some joints, a stiffness or a hold_s, or remove the keyframe");
  }
  if (!q.IsMap() && !(q.IsNull())) {
    c.fail(q, path + ".joints_deg", "expected a mapping", "write `joint_name: degrees` pairs");
  }
  if (q.IsMap()) {
    check_joint_map(c, q, path + ".joints_deg");
    for (const auto& kv : q) {
      const std::string p = yaml_join(path + ".joints_deg", kv.first.as<std::string>());
      const std::size_t j = joint_of(c, model, kv.first, p);
      const Joint& jt = model.joint(j);
      k.q_rad[j] = get_double(c, kv.second, p, jt.lower_rad * kRadToDeg, jt.upper_rad * kRadToDeg) *
                   kDegToRad;
      k.sets_q[j] = true;
    }
  }
  return k;
}

}  // namespace

Motion motion_from_string(const RobotModel& model, const std::string& text,
                          const std::string& file) {
  const YamlContext c{file, kExample};
  const YAML::Node root = load_yaml_text(c, text);
  check_keys(c, root, "", {"keyframes"}, {"description", "bounds"});
  Motion m;
  m.file = file;
  m.name = std::filesystem::path(file).stem().string();
  m.dof = model.dof();
  for (std::size_t j = 0; j < m.dof; ++j) {
    const double v = model.joint(j).velocity_rad_s;
    m.max_velocity_rad_s[j] = v > 0.0 ? v : 1.0;
    m.max_acceleration_rad_s2[j] = m.max_velocity_rad_s[j] / kDefaultTimeToFullSpeedS;
  }
  if (root["description"] && !root["description"].IsScalar()) {
    c.fail(root["description"], "description", "expected text", "write one line of text");
  }
  if (root["bounds"]) read_bounds(c, model, root["bounds"], m);
  const YAML::Node kf = root["keyframes"];
  if (!kf.IsSequence() || kf.size() == 0) {
    c.fail(kf, "keyframes", "expected a non-empty list",
           "list the keyframes as `- joints_deg: ...`");
  }
  m.keyframes.reserve(kf.size());
  for (std::size_t i = 0; i < kf.size(); ++i) {
    m.keyframes.push_back(
        read_keyframe(c, model, kf[i], "keyframes[" + std::to_string(i) + "]", m.dof));
  }
  return m;
}

Motion load_motion(const RobotModel& model, const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path +
                             ": cannot read the motion file; check the path (motions/*.yaml)");
  }
  std::stringstream s;
  s << in.rdbuf();
  return motion_from_string(model, s.str(), path);
}

}  // namespace capstep::control
