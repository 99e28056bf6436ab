#include "control/balance/balance_model_check.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace capstep::control {
namespace {

class Checker {
 public:
  Checker(const std::string& file, const std::string& text) : file_(file) {
    try {
      root_ = YAML::Load(text);
    } catch (const YAML::Exception&) {
      // parse_balance_config has read it already; without lines the messages still name the key.
    }
  }
  [[noreturn]] void fail(const std::string& section, const std::string& key, double value,
                         const std::string& what, const std::string& fix) const {
    std::ostringstream m;
    m << file_;
    if (root_.IsMap() && root_[section] && root_[section][key]) {
      m << ":" << root_[section][key].Mark().line + 1;
    }
    m << ": " << section << "." << key << ": " << value << " m " << what << "; " << fix;
    throw std::runtime_error(m.str());
  }

 private:
  std::string file_;
  YAML::Node root_;
};

std::string metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v << " m";
  return s.str();
}

}  // namespace

void check_balance_against_model(const BalanceConfig& c, const RobotGeometry& g,
                                 const std::string& file, const std::string& yaml_text) {
  const Checker k(file, yaml_text);
  const SteppingGaitParams& gait = c.gait;
  const CaptureStepParams& ctl = c.controller;
  if (!(gait.leg_height < g.straight_leg_m)) {
    k.fail("gait", "leg_height", gait.leg_height,
           "is beyond the legs' reach (straight leg: " + metres(g.straight_leg_m) + " hip to sole)",
           "use the standing pose's hip-to-sole height, " + metres(g.leg_height_m));
  }
  if (!(gait.leg_height > g.folded_leg_m)) {
    k.fail("gait", "leg_height", gait.leg_height,
           "is below the folded leg's hip-to-sole distance (" + metres(g.folded_leg_m) + ")",
           "use the standing pose's hip-to-sole height, " + metres(g.leg_height_m));
  }
  if (std::abs(gait.hip_width - g.hip_width_m) > 1e-3) {
    k.fail("gait", "hip_width", gait.hip_width,
           "differs from the model's hip width (" + metres(g.hip_width_m) + ")",
           "set it to " + metres(g.hip_width_m));
  }
  if (!(ctl.min_step_size >= g.foot_width_m - 1e-6)) {  // 1 um: the corners' rounding
    k.fail("controller", "min_step_size", ctl.min_step_size,
           "is narrower than the feet (" + metres(g.foot_width_m) + " wide): they would collide",
           "set it to at least " + metres(g.foot_width_m) + " plus a margin");
  }
  if (!(ctl.max_step_size <= g.max_lateral_step_m)) {
    k.fail("controller", "max_step_size", ctl.max_step_size,
           "is beyond the legs' lateral reach at leg height " + metres(gait.leg_height) + " (" +
               metres(g.max_lateral_step_m) + ")",
           "set it to at most " + metres(g.max_lateral_step_m));
  }
  if (!(ctl.nominal_step_size >= ctl.min_step_size && ctl.nominal_step_size <= ctl.max_step_size)) {
    k.fail("controller", "nominal_step_size", ctl.nominal_step_size,
           "is outside [min_step_size, max_step_size] = [" + metres(ctl.min_step_size) + ", " +
               metres(ctl.max_step_size) + "]",
           "use the hip width, " + metres(g.hip_width_m));
  }
  if (!(gait.sway_amplitude <= 0.5 * g.hip_width_m)) {
    k.fail("gait", "sway_amplitude", gait.sway_amplitude,
           "moves the trunk beyond the stance hip (half the hip width: " +
               metres(0.5 * g.hip_width_m) + ")",
           "set it to at most " + metres(0.5 * g.hip_width_m));
  }
  if (!(ctl.delta <= 0.5 * ctl.max_step_size)) {
    k.fail("controller", "delta", ctl.delta,
           "is more than half the largest step (" + metres(0.5 * ctl.max_step_size) + ")",
           "use half the hip width, " + metres(0.5 * g.hip_width_m));
  }
  if (!(gait.step_height < gait.leg_height - g.folded_leg_m)) {
    k.fail("gait", "step_height", gait.step_height,
           "lifts the swing sole beyond the folded leg (at most " +
               metres(gait.leg_height - g.folded_leg_m) + " above the stance sole)",
           "lower it");
  }
}

BalanceConfig load_balance_config(const std::string& path, const RobotModel& model) {
  BalanceConfig c = load_balance_config(path);
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  check_balance_against_model(c, measure_robot_geometry(model), path, text.str());
  return c;
}

}  // namespace capstep::control
