// `capstep init --urdf FILE --out DIR`: the first configs for a robot capstep has not seen.
// Writes DIR/robot.yaml (control/model/config_skeleton.hpp: joints, servo guesses, soles, IMU,
// mesh search path, and a bent-knee standing pose checked on the loaded model), DIR/balance.yaml
// (control/balance/balance_skeleton.hpp: every geometric value from the model, with where it came
// from), DIR/actuation.yaml and DIR/sim.yaml (the shipped simulator config with the default servo
// gains for every model: its per-model gains are the shipped robot's); each is loaded back with
// capstep's loaders before it is kept.
// Refuses to overwrite unless --force. docs/your-robot.md walks through the result.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_model_check.hpp"
#include "control/balance/balance_skeleton.hpp"
#include "control/kinematics/robot_geometry.hpp"
#include "control/model/config_skeleton.hpp"
#include "control/model/robot_model.hpp"
#include "sim/sim_config.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capstep::control;

struct InitArgs {
  std::string urdf;
  std::string out;
  double knee_deg = 40.0;
  bool force = false;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the URDF; check the path");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

// The shipped simulator config, its servo.model_gains (tuned for the shipped robot's servos) left
// empty so every model runs the default gains, which actuation.yaml repeats.
std::string sim_config_for_any_robot(const std::string& shipped) {
  const std::string from = "  model_gains:";
  const std::string to = "  joint_gains:";
  const auto a = shipped.find(from), b = shipped.find(to);
  if (a == std::string::npos || b == std::string::npos || b < a) return shipped;
  return shipped.substr(0, a) +
         "  model_gains: {}          # capstep init: the default gains above for every model\n" +
         shipped.substr(b);
}

void run_init(const InitArgs& a) {
  const std::string xml = slurp(a.urdf);
  fs::create_directories(a.out);
  const fs::path robot = fs::path(a.out) / "robot.yaml";
  const fs::path balance = fs::path(a.out) / "balance.yaml";
  const fs::path actuation = fs::path(a.out) / "actuation.yaml";
  const fs::path sim = fs::path(a.out) / "sim.yaml";
  for (const auto& p : {robot, balance, actuation, sim}) {
    if (fs::exists(p) && !a.force) {
      throw std::runtime_error(p.string() + " exists; pass --force to overwrite it");
    }
  }
  // Pass 1: no standing pose, to load the model; pass 2 with the bent-knee pose.
  ConfigSkeleton first = make_config_skeleton(xml, a.urdf, robot.string(), {});
  const RobotModel straight =
      RobotModel::from_strings(xml, first.robot_yaml, a.urdf, robot.string());
  const std::vector<std::string> pose = bent_knee_standing_pose(straight, 0.5 * a.knee_deg);
  ConfigSkeleton sk = make_config_skeleton(xml, a.urdf, robot.string(), pose);
  write(robot, sk.robot_yaml);
  const RobotModel model = RobotModel::load(a.urdf, robot.string());
  const RobotGeometry g = measure_robot_geometry(model);
  const std::string problem = check_standing_pose(g);
  if (!problem.empty()) {
    throw std::runtime_error(robot.string() + ": the standing pose does not stand: " + problem +
                             "edit standing_pose_deg (docs/your-robot.md)");
  }
  write(balance, make_balance_skeleton(g, a.urdf));
  write(actuation, make_actuation_skeleton(sk.servo_models));
  write(sim, sim_config_for_any_robot(slurp(capstep::tools::data_file("config/sim.yaml"))));
  (void)load_balance_config(balance.string(), model);  // as the commands load it
  (void)load_actuation_config(actuation.string(), model);
  capstep::sim::load_sim_config(sim.string()).validate();
  std::printf("capstep init: %s (%zu joints, %.3f kg)\n", a.urdf.c_str(), model.dof(),
              model.total_mass());
  std::printf(
      "  CoM height %.4f m (omega %.3f 1/s), hip width %.4f m, leg height %.4f m "
      "(straight %.4f m), foot %.3f x %.3f m\n",
      g.com_height_m, g.omega, g.hip_width_m, g.leg_height_m, g.straight_leg_m, g.foot_length_m,
      g.foot_width_m);
  for (const auto& n : sk.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  wrote %s, %s, %s, %s\n", robot.c_str(), balance.c_str(), actuation.c_str(),
              sim.c_str());
  std::printf(
      "  next: capstep identify --urdf %s --robot-config %s --config %s "
      "--actuation-config %s --sim-config %s\n",
      a.urdf.c_str(), robot.c_str(), balance.c_str(), actuation.c_str(), sim.c_str());
}

const capstep::tools::CommandRegistration kInit{[](CLI::App& app) {
  auto args = std::make_shared<InitArgs>();
  auto* cmd =
      app.add_subcommand("init", "Write the robot, balance and actuation configs for a URDF");
  cmd->add_option("--urdf", args->urdf, "The robot's URDF")->required();
  cmd->add_option("--out", args->out, "Folder to write robot.yaml, balance.yaml, actuation.yaml")
      ->required();
  cmd->add_option("--knee-deg", args->knee_deg, "Knee bend of the standing pose (degrees)")
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Overwrite existing files");
  cmd->callback([args] {
    try {
      run_init(*args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "capstep init: %s\n", e.what());
      throw capstep::tools::ExitCode{2};
    }
  });
}};

}  // namespace
