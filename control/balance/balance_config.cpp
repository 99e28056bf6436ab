#include "control/balance/balance_config.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace capstep::control {
namespace {

[[noreturn]] void fail(const std::string& name, const YAML::Node& node, const std::string& key,
                       const std::string& what) {
  std::ostringstream os;
  os << name;
  if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
  os << ": " << key << ": " << what;
  throw std::runtime_error(os.str());
}

// Reads the keys of one mapping section, rejecting unknown and missing ones.
class Section {
 public:
  Section(const std::string& file, const YAML::Node& root, const std::string& key)
      : file_(file), key_(key), node_(key.empty() ? root : root[key]) {
    if (!node_.IsDefined())
      fail(file_, root, key_, "section missing; copy it from config/balance.yaml");
    if (!node_.IsMap()) fail(file_, node_, key_, "must be a mapping of key: value");
  }
  double number(const std::string& k) {
    const YAML::Node v = get(k);
    try {
      return v.as<double>();
    } catch (const YAML::Exception&) {
      fail(file_, v, path(k), "expected a number, got '" + v.Scalar() + "'");
    }
  }
  int integer(const std::string& k) {
    const YAML::Node v = get(k);
    try {
      return v.as<int>();
    } catch (const YAML::Exception&) {
      fail(file_, v, path(k), "expected an integer, got '" + v.Scalar() + "'");
    }
  }
  std::string text(const std::string& k) {
    const YAML::Node v = get(k);
    if (!v.IsScalar()) fail(file_, v, path(k), "expected a string");
    return v.Scalar();
  }
  YAML::Node node(const std::string& k) { return get(k); }
  // Call after all reads: anything left is a typo.
  void finish(const std::set<std::string>& also_allowed = {}) {
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      // yaml-cpp keeps both entries of a repeated key and lookups see the first only.
      if (!seen.insert(k).second)
        fail(file_, kv.first, path(k), "duplicate key; keep one (the earlier one would win)");
      if (!used_.count(k) && !also_allowed.count(k)) {
        fail(file_, kv.first, path(k),
             "unknown key (typo?); the known keys are in config/balance.yaml");
      }
    }
  }
  std::string path(const std::string& k) const { return key_.empty() ? k : key_ + "." + k; }
  const std::string& file() const { return file_; }

 private:
  YAML::Node get(const std::string& k) {
    used_.insert(k);
    const YAML::Node v = node_[k];
    if (!v.IsDefined() || v.IsNull())
      fail(file_, node_, path(k), "missing; add it (see config/balance.yaml)");
    return v;
  }
  std::string file_, key_;
  YAML::Node node_;
  std::set<std::string> used_;
};

void check(const std::string& file, const YAML::Node& node, const std::string& section,
           const std::string& err) {
  if (!err.empty()) fail(file, node, section, err);
}

}  // namespace

BalanceConfig parse_balance_config(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(name + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
  BalanceConfig c;
  Section top(name, root, "");
  const std::string mode = top.text("mode");
  if (!parse_balance_mode(mode, c.mode)) {
    fail(name, root["mode"], "mode",
         "'" + mode + "' is not one of open_loop, timing, timing_step, timing_step_learning");
  }

  c.startup_open_loop_steps = top.integer("startup_open_loop_steps");
  if (c.startup_open_loop_steps < 0 || c.startup_open_loop_steps > 100) {
    fail(name, root["startup_open_loop_steps"], "startup_open_loop_steps", "must be in [0, 100]");
  }

  Section ctl(name, root, "controller");
  CaptureStepParams& p = c.controller;
  p.omega_gravity = ctl.number("omega");
  p.identified_c = ctl.number("identified_c");
  if (!(p.identified_c >= 0.0 && p.identified_c <= 400.0)) {
    fail(name, root["controller"]["identified_c"], "controller.identified_c",
         "must be in [0, 400] 1/s^2 (0: not identified, the controller uses omega)");
  }
  p.omega = p.identified_c > 0.0 ? std::sqrt(p.identified_c) : p.omega_gravity;
  p.identified_pivot = ctl.number("identified_pivot");
  if (p.identified_c == 0.0 && p.identified_pivot != 0.0) {
    fail(name, root["controller"]["identified_pivot"], "controller.identified_pivot",
         "must be 0 while identified_c is 0 (the pivot belongs to the fitted pendulum)");
  }
  p.alpha = ctl.number("alpha");
  p.delta = ctl.number("delta");
  p.open_loop_step_time = ctl.number("open_loop_step_time");
  p.nominal_step_size = ctl.number("nominal_step_size");
  p.crossing_wait_time = ctl.number("crossing_wait_time");
  p.max_step_time = ctl.number("max_step_time");
  p.min_step_size = ctl.number("min_step_size");
  p.max_step_size = ctl.number("max_step_size");
  p.zmp_limit = ctl.number("zmp_limit");
  ctl.finish();
  check(name, root["controller"], "controller", validate(p));

  Section lrn(name, root, "learner");
  StepLearnerParams& l = c.learner;
  l.y_min = lrn.number("y_min");
  l.y_max = lrn.number("y_max");
  l.y_nodes = lrn.integer("y_nodes");
  l.ydot_min = lrn.number("ydot_min");
  l.ydot_max = lrn.number("ydot_max");
  l.ydot_nodes = lrn.integer("ydot_nodes");
  l.eta = lrn.number("eta");
  l.max_correction = lrn.number("max_correction");
  l.max_error = lrn.number("max_error");
  l.disturbance_energy = lrn.number("disturbance_energy");
  l.record_from_phase = lrn.number("record_from_phase");
  const std::string mode_text = lrn.text("update_mode");
  if (mode_text == "per_cell") {
    l.update_mode = LearnerUpdateMode::per_cell;
  } else if (mode_text == "per_sample") {
    l.update_mode = LearnerUpdateMode::per_sample;
  } else {
    fail(name, root["learner"]["update_mode"], "learner.update_mode",
         "'" + mode_text + "' is not per_cell or per_sample");
  }
  c.learner_table = lrn.text("table");
  lrn.finish();
  check(name, root["learner"], "learner", validate(l));

  Section gait(name, root, "gait");
  SteppingGaitParams& g = c.gait;
  g.hip_width = gait.number("hip_width");
  g.leg_height = gait.number("leg_height");
  g.step_height = gait.number("step_height");
  g.sway_amplitude = gait.number("sway_amplitude");
  g.min_step_time = gait.number("min_step_time");
  g.max_step_time = gait.number("max_step_time");
  g.touchdown_hysteresis = gait.number("touchdown_hysteresis");
  g.early_touchdown_phase = gait.number("early_touchdown_phase");
  g.lift_start_phase = gait.number("lift_start_phase");
  g.sagittal_gain = gait.number("sagittal_gain");
  g.sagittal_max_step = gait.number("sagittal_max_step");
  g.sagittal_position_gain = gait.number("sagittal_position_gain");
  g.trunk_lean = gait.number("trunk_lean");
  g.step_rate_filter_s = gait.number("step_rate_filter_s");
  const std::string profile = gait.text("sway_profile");
  if (profile == "sine") {
    g.sway_profile = SwayProfile::sine;
  } else if (profile == "lip") {
    g.sway_profile = SwayProfile::lip;
  } else {
    fail(name, root["gait"]["sway_profile"], "gait.sway_profile",
         "'" + profile + "' is not sine or lip");
  }
  const std::string single = gait.text("single_support");
  if (single == "sway") {
    g.single_support = SingleSupport::sway;
  } else if (single == "hold") {
    g.single_support = SingleSupport::hold;
  } else {
    fail(name, root["gait"]["single_support"], "gait.single_support",
         "'" + single + "' is not sway or hold");
  }
  // The sway is a design of the gait, computed for the model's pendulum (sqrt(g/h)): were it
  // computed with the identified omega, identifying would change the gait it identified.
  g.lip_omega = p.omega_gravity;
  g.lip_step_time = p.open_loop_step_time;
  gait.finish();
  check(name, root["gait"], "gait", validate(g));

  Section walk(name, root, "walk");
  WalkLimits& w = c.walk;
  w.max_forward_speed = walk.number("max_forward_speed");
  w.max_sideways_speed = walk.number("max_sideways_speed");
  w.max_turn_rate = walk.number("max_turn_rate");
  w.max_acceleration = walk.number("max_acceleration");
  w.max_angular_acceleration = walk.number("max_angular_acceleration");
  walk.finish();
  check(name, root["walk"], "walk", validate(w));

  top.finish({"controller", "learner", "gait", "walk"});
  return c;
}

BalanceConfig load_balance_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_balance_config(ss.str(), path);
}

void write_alpha_delta(const std::string& path, double alpha, double delta) {
  write_identified(path, alpha, delta, std::nullopt);
}

std::string with_balance_value(const std::string& yaml_text, const std::string& section,
                               const std::string& key, const std::string& value,
                               const std::string& name) {
  std::istringstream in(yaml_text);
  std::ostringstream out;
  std::string line;
  std::string current;  // the top-level section the line is in
  int replaced = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') {
      const std::size_t colon = line.find(':');
      current = colon == std::string::npos ? "" : line.substr(0, colon);
    }
    // An indented "key: <value>  # comment" line of the section.
    const std::size_t indent = line.find_first_not_of(' ');
    if (current == section && indent != std::string::npos && indent > 0 &&
        line.compare(indent, key.size() + 1, key + ":") == 0) {
      std::string head = line.substr(0, indent + key.size() + 1) + " " + value;
      // Keep a comment where it was, at least one space after the value.
      const std::size_t hash = line.find('#', indent);
      if (hash != std::string::npos) {
        head += std::string(hash > head.size() ? hash - head.size() : 1, ' ') + line.substr(hash);
      }
      line = head;
      ++replaced;
    }
    out << line << "\n";
  }
  if (replaced != 1) {
    throw std::runtime_error(name + ": " + section + "." + key + ": " +
                             (replaced == 0 ? "no such line" : "more than one line") +
                             "; restore the file from config/balance.yaml");
  }
  return out.str();
}

void write_identified(const std::string& path, double alpha, double delta,
                      std::optional<double> identified_c, double identified_pivot) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  char value[32];
  std::snprintf(value, sizeof value, "%.4f", alpha);
  std::string text = with_balance_value(ss.str(), "controller", "alpha", value, path);
  std::snprintf(value, sizeof value, "%.4f", delta);
  text = with_balance_value(text, "controller", "delta", value, path);
  if (identified_c) {
    std::snprintf(value, sizeof value, "%.2f", *identified_c);
    text = with_balance_value(text, "controller", "identified_c", value, path);
    std::snprintf(value, sizeof value, "%.4f", *identified_c > 0.0 ? identified_pivot : 0.0);
    text = with_balance_value(text, "controller", "identified_pivot", value, path);
  }
  write_balance_text(path, text);
}

void write_balance_text(const std::string& path, const std::string& text) {
  parse_balance_config(text, path);  // refuse to write something we could not load back
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write '" + tmp + "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace: " + std::strerror(e));
  }
}

}  // namespace capstep::control
