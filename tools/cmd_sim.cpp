// `capstep sim stand`: the robot stands under position control in the ODE simulation; prints
// CoM and attitude drift, contacts, whether it fell and the real-time factor.
#include "control/model/robot_model.hpp"
#include "sim/model_adapter.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulation.hpp"
#include "sim/stand_run.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>

namespace {

/// A shipped data file: the source tree when run from a build, else the installed copy.
using capstep::tools::data_file;

struct StandArgs {
  double duration_s = 10.0;
  std::string urdf = data_file("models/teensize.urdf");
  std::string robot_config = data_file("config/robot.yaml");
  std::string sim_config = data_file("config/sim.yaml");
  long long seed = -1;
  std::string solver;
  int iterations = 0;
  double step_s = 0.0;
  std::string actuation;
  bool no_noise = false;
  bool step_in_place = false;
  bool real_time = false;
  capstep::sim::SteppingParams stepping;
};

void run_stand_command(const StandArgs& a) {
  using namespace capstep;
  sim::SimConfig cfg = sim::load_sim_config(a.sim_config);
  if (a.seed >= 0) cfg.seed = static_cast<std::uint64_t>(a.seed);
  if (!a.solver.empty()) {
    if (a.solver == "quickstep") {
      cfg.physics.solver = sim::Solver::quickstep;
    } else if (a.solver == "dworldstep") {
      cfg.physics.solver = sim::Solver::dworldstep;
    } else {
      std::fprintf(stderr, "capstep sim stand: --solver %s: use quickstep or dworldstep\n",
                   a.solver.c_str());
      throw tools::ExitCode{2};
    }
  }
  if (!a.actuation.empty()) {
    if (a.actuation == "implicit_motor") {
      cfg.physics.actuation = sim::Actuation::implicit_motor;
    } else if (a.actuation == "explicit_torque") {
      cfg.physics.actuation = sim::Actuation::explicit_torque;
    } else {
      std::fprintf(stderr,
                   "capstep sim stand: --actuation %s: use implicit_motor or explicit_torque\n",
                   a.actuation.c_str());
      throw tools::ExitCode{2};
    }
  }
  if (a.iterations > 0) cfg.physics.iterations = a.iterations;
  if (a.step_s > 0.0) cfg.physics.step_s = a.step_s;
  if (a.no_noise) cfg.noise = false;
  cfg.validate();

  const auto model = control::RobotModel::load(a.urdf, a.robot_config);
  const sim::RobotDescription robot = sim::describe_robot(model);
  sim::Simulation sim(robot, cfg);
  sim::StandOptions opt;
  opt.duration_s = a.duration_s;
  opt.settle_s = std::min(1.0, 0.5 * a.duration_s);
  opt.control_period_s = 1.0 / model.config().servo_rate_hz;
  opt.step_in_place = a.step_in_place;
  opt.stepping = a.stepping;
  opt.real_time = a.real_time;
  const sim::StandSummary s = sim::run_stand(sim, opt);

  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::printf("robot: %s, %zu joints, %.2f kg; solver %s, %d iterations, step %.4g s, %s\n",
              std::string(model.name()).c_str(), robot.joints.size(), robot.total_mass_kg(),
              sim::to_string(cfg.physics.solver), cfg.physics.iterations, cfg.physics.step_s,
              sim::to_string(cfg.physics.actuation));
  std::printf("simulated: %.3f s (drift measured after %.2f s of settling), seed %llu\n",
              s.sim_time_s, opt.settle_s, static_cast<unsigned long long>(cfg.seed));
  std::printf("CoM: settled (%.4f, %.4f, %.4f) m, end (%.4f, %.4f, %.4f) m, drift %.2f mm\n",
              s.com_settled.x(), s.com_settled.y(), s.com_settled.z(), s.com_end.x(), s.com_end.y(),
              s.com_end.z(), s.com_drift_m * 1e3);
  std::printf(
      "attitude: tilt settled %.3f deg, tilt drift %.4f deg, yaw drift %.4f deg, max tilt "
      "%.3f deg\n",
      s.tilt_settled_rad * kDeg, s.tilt_drift_rad * kDeg, s.yaw_drift_rad * kDeg,
      s.max_tilt_rad * kDeg);
  std::printf("contacts at end: %d foot points, %d other points\n", s.foot_points_end,
              s.other_points_end);
  if (s.fell) {
    std::printf("fell: yes (%s at %.3f s)\n", sim::to_string(s.fall), s.fall_time_s);
  } else {
    std::printf("fell: no\n");
  }
  if (a.real_time) {
    std::printf("real-time pacing: %llu physics catch-ups cut short by a deadline\n",
                static_cast<unsigned long long>(s.lag_events));
  }
  std::printf("real-time factor: %.1f\n", s.real_time_factor);
  if (s.fell) throw tools::ExitCode{3};
}

const capstep::tools::CommandRegistration kSim{[](CLI::App& app) {
  auto* sim = app.add_subcommand("sim", "Run the robot in the ODE simulation");
  sim->require_subcommand(1);
  auto* stand = sim->add_subcommand("stand", "Stand under position control and report drift");
  auto args = std::make_shared<StandArgs>();
  stand->add_option("--duration", args->duration_s, "Simulated seconds")
      ->check(capstep::tools::finite_in(0.01, 3600.0, "s"))
      ->capture_default_str();
  stand->add_option("--seed", args->seed, "Noise and solver seed (default: sim config)")
      ->check(CLI::Range(0LL, 1LL << 62));
  stand->add_option("--solver", args->solver, "quickstep or dworldstep (default: sim config)");
  stand->add_option("--iterations", args->iterations, "QuickStep iterations (default: sim config)")
      ->check(CLI::Range(1, 1000));
  stand->add_option("--step", args->step_s, "Physics step in seconds (default: sim config)")
      ->check(capstep::tools::finite_in(1e-5, 0.01, "s"));
  stand->add_option("--actuation", args->actuation, "implicit_motor or explicit_torque");
  stand->add_flag("--no-noise", args->no_noise, "Turn sensor noise off");
  stand->add_flag("--step-in-place", args->step_in_place,
                  "Run the open-loop stepping-in-place pattern (hip-roll sway + leg lift)");
  stand->add_flag("--real-time", args->real_time,
                  "Pace the loop in real time (1 kHz absolute deadlines) instead of lockstep");
  stand->add_option("--step-frequency", args->stepping.frequency_hz, "Stepping cycles per second")
      ->check(capstep::tools::finite_in(0.1, 5.0, "Hz"))
      ->capture_default_str();
  stand->add_option("--step-roll", args->stepping.roll_amplitude_rad, "Sway amplitude (rad)")
      ->check(capstep::tools::finite_in(0.0, 0.5, "rad"))
      ->capture_default_str();
  stand->add_option("--step-lift", args->stepping.knee_lift_rad, "Knee lift (rad)")
      ->check(capstep::tools::finite_in(0.0, 1.5, "rad"))
      ->capture_default_str();
  stand->add_option("--urdf", args->urdf, "Robot URDF")->capture_default_str();
  stand->add_option("--robot-config", args->robot_config, "Robot config")->capture_default_str();
  stand->add_option("--sim-config", args->sim_config, "Simulator config")->capture_default_str();
  stand->callback([args] { run_stand_command(*args); });
}};

}  // namespace
