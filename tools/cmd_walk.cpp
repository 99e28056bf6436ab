// `capstep walk`: undisturbed stepping on the spot in the lockstep simulation, per controller and
// seed: does the robot fall, how hot do its servos get, how often does the thermal guard stop
// it. The check that a robot and its gait walk at all before the push experiment pushes them,
// and that no servo is driven past what it sustains.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_config.hpp"
#include "control/balance/balance_model_check.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "control/model/robot_model.hpp"
#include "sim/walk_run.hpp"
#include "sim/sim_config.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

using namespace capstep;

struct WalkArgs {
  tools::RobotFiles files;
  std::vector<std::string> controllers{"open_loop", "timing", "timing_step",
                                       "timing_step_learning"};
  std::vector<long long> seeds{1, 2, 3, 4, 5, 6};
  double duration_s = 60.0;
  double stand_s = 0.5;
  std::string csv;    // one row per controller and seed
  std::string trace;  // per-cycle CSV of a single run
  std::vector<double> velocity{0.0, 0.0, 0.0};  // v_x [m/s], v_y [m/s], omega_z [rad/s]
};

void run_walk(const WalkArgs& a) {
  const control::RobotModel model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  const control::BalanceConfig base = control::load_balance_config(a.files.balance_config, model);
  const control::ActuationConfig actuation =
      control::load_actuation_config(a.files.actuation_config, model);
  const sim::SimConfig sim_base = sim::load_sim_config(a.files.sim_config);
  std::ofstream csv;
  if (!a.csv.empty()) {
    csv.open(a.csv);
    if (!csv) throw std::runtime_error(a.csv + ": cannot create the file; check the folder");
    csv << "controller,seed,duration_s,fell,fell_after_s,steps,hottest_c,hottest_joint,"
           "max_current_a,max_current_joint,thermal_stops\n";
  }
  std::printf("undisturbed stepping, %.0f s per run (after %.1f s standing), lockstep simulation\n",
              a.duration_s, a.stand_s);
  std::printf("%-22s %5s  %-16s %6s  %-24s %-24s %s\n", "controller", "seed", "fell", "steps",
              "hottest servo", "largest current", "thermal stops");
  int falls = 0;
  double hottest = 0.0;
  const bool walking = a.velocity[0] != 0.0 || a.velocity[1] != 0.0 || a.velocity[2] != 0.0;
  std::vector<sim::WalkOutcome> walked;
  if (walking) {
    const control::WalkVelocity v = control::clamp_to_limits(base.walk, {a.velocity[0], a.velocity[1], a.velocity[2]});
    std::printf("walking at v_x %.3f m/s, v_y %.3f m/s, omega_z %.3f rad/s (after the walk limits); "
                "velocity measured from 5 s of stepping on\n", v.v_x, v.v_y, v.omega_z);
  }
  std::vector<double> joint_hottest(model.dof(), 0.0);
  for (const std::string& c : a.controllers) {
    control::BalanceConfig balance = base;
    if (!control::parse_balance_mode(c, balance.mode))
      throw std::invalid_argument("--controllers " + c +
                                  ": use open_loop, timing, timing_step or timing_step_learning");
    for (const long long seed : a.seeds) {
      sim::SimConfig sim_cfg = sim_base;
      sim_cfg.seed = static_cast<std::uint64_t>(seed);
      std::FILE* trace = nullptr;
      if (!a.trace.empty()) {
        trace = std::fopen(a.trace.c_str(), "w");
        if (!trace) throw std::runtime_error(a.trace + ": cannot create the trace file");
        sim::write_walk_trace_header(trace);
      }
      sim::WalkSpec spec;
      spec.stand_s = a.stand_s;
      spec.duration_s = a.duration_s;
      spec.velocity = {a.velocity[0], a.velocity[1], a.velocity[2]};
      spec.trace = trace;
      const sim::WalkOutcome r = sim::walk_in_sim(model, balance, actuation, sim_cfg, sim_cfg.seed, spec);
      if (trace) std::fclose(trace);
      if (walking && r.measured_s > 0.0) {
        walked.push_back(r);
      }
      falls += r.fell ? 1 : 0;
      hottest = std::max(hottest, r.hottest_c);
      for (std::size_t j = 0; j < model.dof(); ++j)
        joint_hottest[j] = std::max(joint_hottest[j], r.joint_hottest_c[j]);
      char fell[32];
      if (r.fell)
        std::snprintf(fell, sizeof fell, "after %.2f s", r.fell_after_s);
      else
        std::snprintf(fell, sizeof fell, "no");
      std::printf("%-22s %5lld  %-16s %6llu  %5.1f C %-16s %4.2f A %-17s %d\n", c.c_str(), seed,
                  fell, static_cast<unsigned long long>(r.steps), r.hottest_c,
                  model.joint(r.hottest_joint).name.c_str(), r.max_current_a,
                  model.joint(r.max_current_joint).name.c_str(), r.thermal_stops);
      if (csv) {
        csv << c << "," << seed << "," << a.duration_s << "," << (r.fell ? 1 : 0) << ","
            << r.fell_after_s << "," << r.steps << "," << r.hottest_c << ","
            << model.joint(r.hottest_joint).name << "," << r.max_current_a << ","
            << model.joint(r.max_current_joint).name << "," << r.thermal_stops << "\n";
      }
    }
  }
  std::printf("%d falls in %zu runs; hottest servo %.1f C\n", falls,
              a.controllers.size() * a.seeds.size(), hottest);
  for (const sim::WalkOutcome& w : walked) {
    std::printf("walked over %.1f s: v_x %.4f m/s, v_y %.4f m/s, omega_z %.4f rad/s (truth); "
                "leg odometry %.4f, %.4f, %.4f\n", w.measured_s, w.walked.v_x, w.walked.v_y,
                w.walked.omega_z, w.odometry.v_x, w.odometry.v_y, w.odometry.omega_z);
  }
  // Every joint's peak, so a change to one joint's servos shows what it did to the others' heat.
  std::printf("hottest per joint:");
  for (std::size_t j = 0; j < model.dof(); ++j)
    std::printf(" %s %.1f C%s", model.joint(j).name.c_str(), joint_hottest[j],
                j + 1 < model.dof() ? "," : "\n");
  if (falls > 0) throw tools::ExitCode{3};
}

const tools::CommandRegistration kWalk{[](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "walk", "Undisturbed stepping on the spot per controller and seed: falls, servo heat");
  auto a = std::make_shared<WalkArgs>();
  cmd->add_option("--controllers", a->controllers, "Controllers to walk")
      ->check(CLI::IsMember({"open_loop", "timing", "timing_step", "timing_step_learning"}))
      ->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "Simulation seeds, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(0LL, 1LL << 62))
      ->capture_default_str();
  cmd->add_option("--duration", a->duration_s, "Simulated seconds of stepping per run")
      ->check(tools::finite_in(1.0, 36000.0, "s"))
      ->capture_default_str();
  cmd->add_option("--velocity", a->velocity,
                  "Walk at v_x [m/s], v_y [m/s], omega_z [rad/s], comma-separated (0,0,0: on the spot)")
      ->delimiter(',')
      ->expected(3)
      ->check(tools::finite_in(-5.0, 5.0, "m/s or rad/s"))
      ->capture_default_str();
  cmd->add_option("--csv", a->csv, "Write one row per run to this CSV file");
  cmd->add_option("--trace", a->trace, "Write a per-cycle CSV of the run (one controller, one seed)");
  tools::add_robot_file_options(cmd, a->files);
  cmd->callback([a] {
    if (!a->trace.empty() && a->controllers.size() * a->seeds.size() != 1)
      throw CLI::ValidationError("--trace", "one trace per run: give one controller and one seed");
    run_walk(*a);
  });
}};

}  // namespace
