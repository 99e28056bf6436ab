// `capstep motion check FILE`: loads a keyframe motion file against the robot model and reports
// every keyframe (exit 0), or the first error naming the file, the line, the key and the fix
// (exit 2). `capstep motion play NAME`: plays motions/NAME.yaml (or a file) on the simulated
// robot in lockstep from the standing pose, or lying prone or supine for a get-up, and reports
// how it ended: trunk tilt and height, contacts, the servos' peak torque, standing or not; with
// --hw hil or --hw real --hardware FILE through the drivers (the emulated devices, or the robot
// after its start-up), reporting what the devices read.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/model/robot_model.hpp"
#include "control/motion/motion_file.hpp"
#include "control/motion/motion_player.hpp"
#include "sim/model_adapter.hpp"
#include "sim/motion_run.hpp"
#include "sim/motion_trace.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulation.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/stop_signal.hpp"
#include "control/actuation/actuation_config.hpp"
#include "tools/process/hardware_config.hpp"
#include "tools/process/hil_rig.hpp"
#include "tools/process/motion_session.hpp"
#include "tools/real_startup.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

using capstep::tools::data_file;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct MotionArgs {
  std::string motion;
  std::string hw = "sim";
  std::string from = "standing";
  long long seed = 1;
  double settle_s = 1.0;
  double trace_s = 0.0;          ///< print the ground truth every trace_s (0: not)
  bool trace_contacts = false;  ///< with the trace: the bodies on the ground
  std::string hardware;  ///< --hw real: the hardware file
  capstep::tools::RobotFiles files;
};

/// NAME -> motions/NAME.yaml; a path (with a '/' or ending in .yaml) as given.
std::string motion_path(const std::string& name) {
  if (name.find('/') != std::string::npos || std::filesystem::path(name).extension() == ".yaml")
    return name;
  return data_file("motions/" + name + ".yaml");
}

capstep::control::Motion load_or_exit(const capstep::control::RobotModel& model,
                                      const std::string& path) {
  try {
    return capstep::control::load_motion(model, path);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    throw capstep::tools::ExitCode{2};
  }
}

void run_check(const MotionArgs& a) {
  using namespace capstep;
  const auto model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  const control::Motion m = load_or_exit(model, motion_path(a.motion));
  // The duration of each keyframe as played from the standing pose (the bounds may stretch it).
  control::MotionPlayer player;
  control::MotionPlayer::Pose q{}, s{};
  const auto standing = model.standing_pose();
  for (std::size_t j = 0; j < model.dof(); ++j) q[j] = standing[j], s[j] = 1.0;
  player.start(m, q, s);
  ActuatorCommand cmd{};
  constexpr double dt = 1e-3;
  std::vector<double> end_s(m.keyframes.size(), 0.0);
  std::size_t done = 0;
  while (player.step(dt, cmd)) {
    while (done < player.keyframe()) end_s[done++] = player.elapsed_s();
  }
  while (done < m.keyframes.size()) end_s[done++] = player.elapsed_s();
  std::printf("%s: %zu keyframes, %zu joints\n", m.file.c_str(), m.keyframes.size(), m.dof);
  for (std::size_t k = 0; k < m.keyframes.size(); ++k) {
    std::size_t joints = 0;
    for (std::size_t j = 0; j < m.dof; ++j) joints += m.keyframes[k].sets_q[j] ? 1 : 0;
    std::printf("  keyframe %zu (line %d): %zu joints, %.3f s played from standing\n", k,
                m.keyframes[k].line, joints, end_s[k] - (k > 0 ? end_s[k - 1] : 0.0));
  }
  std::printf("ok: %.3f s in all, within the velocity and acceleration bounds\n",
              player.elapsed_s());
}

/// What the devices reported while a motion played through the drivers (hil, real).
void print_session(const capstep::control::RobotModel& model, const capstep::control::Motion& m,
                   const capstep::tools::MotionSessionResult& r) {
  auto joint = [&](int j) { return j >= 0 ? model.joint(std::size_t(j)).name.c_str() : "-"; };
  std::printf("motion %s: played %.3f s%s, %llu cycles, %llu overruns\n", m.name.c_str(),
              r.played_s, r.completed ? "" : " (stopped by a signal)",
              static_cast<unsigned long long>(r.cycles),
              static_cast<unsigned long long>(r.overruns));
  std::printf("end: largest joint error %.1f deg (%s), peak current %.2f A (%s), %llu stale joint "
              "readings\n",
              r.final_error_rad * kDeg, joint(r.final_error_joint), r.peak_current_a,
              joint(r.peak_current_joint), static_cast<unsigned long long>(r.stale_reads));
  std::printf("loop allocations %llu after warm-up\n",
              static_cast<unsigned long long>(r.allocations_after_warmup));
}

/// The loop of a motion played through the drivers: the servo rate, SCHED_FIFO 80 when allowed.
capstep::rt::LoopOptions session_loop(const capstep::control::RobotModel& model) {
  capstep::rt::LoopOptions loop;
  loop.period_ns = static_cast<std::int64_t>(1e9 / model.config().servo_rate_hz + 0.5);
  loop.realtime = capstep::rt::RealtimeOptions::full(80, -1);
  loop.warmup_cycles = 100;
  loop.stop_on_signal = true;
  return loop;
}

/// --hw hil: the real drivers on the emulated devices (the robot standing in their ODE world);
/// --hw real: the robot's start-up from the hardware file, then the motion; torque off after the
/// settle time (support the robot).
void run_play_on_devices(const MotionArgs& a) {
  using namespace capstep;
  if (a.from != "standing") {
    std::fprintf(stderr,
                 "capstep motion play: --from %s: only --hw sim places the robot lying; with --hw "
                 "%s the motion starts from where the robot is (omit --from)\n",
                 a.from.c_str(), a.hw.c_str());
    throw tools::ExitCode{2};
  }
  if (a.hw == "real" && a.hardware.empty()) {
    std::fprintf(stderr, "capstep motion play: --hw real needs --hardware FILE (start from %s)\n",
                 tools::data_file("config/hardware.yaml").c_str());
    throw tools::ExitCode{2};
  }
  const auto model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  const control::Motion m = load_or_exit(model, motion_path(a.motion));
  if (a.hw == "hil") {
    sim::SimConfig cfg = sim::load_sim_config(a.files.sim_config);
    cfg.seed = static_cast<std::uint64_t>(a.seed);
    tools::HilRig rig(model, cfg, tools::HilOptions{});
    std::printf("capstep motion play: %s through the real drivers on emulated devices (servos on "
                "%s, IMU on a CAN socket stand-in)\n",
                m.name.c_str(), rig.servo_port().c_str());
    rt::install_stop_signal_handlers();
    const tools::MotionSessionResult r =
        tools::play_motion_on_hardware(rig.hardware(), m, session_loop(model), a.settle_s);
    rig.hardware().deactivate();
    print_session(model, m, r);
    rig.print_counters();
    return;
  }
  const control::ActuationConfig actuation =
      control::load_actuation_config(a.files.actuation_config, model);
  const tools::HardwareConfig hw = tools::load_hardware_config(a.hardware, model);
  std::printf("capstep motion play: %s on the robot (%s)\n", m.name.c_str(), a.hardware.c_str());
  std::fflush(stdout);
  const std::unique_ptr<tools::RealRig> rig =
      tools::start_real_robot(model, actuation, hw, "motion play");
  const tools::MotionSessionResult r =
      tools::play_motion_on_hardware(rig->hardware(), m, session_loop(model), a.settle_s);
  rig->hardware().deactivate();
  std::printf("torque off\n");
  print_session(model, m, r);
  rig->print_counters();
}

void run_play(const MotionArgs& a) {
  using namespace capstep;
  if (a.hw != "sim") {
    run_play_on_devices(a);
    return;
  }
  const auto model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  const control::Motion m = load_or_exit(model, motion_path(a.motion));
  sim::SimConfig cfg = sim::load_sim_config(a.files.sim_config);
  const sim::RobotDescription robot = sim::describe_robot(model);
  sim::Simulation sim(robot, cfg);
  sim.reset(static_cast<std::uint64_t>(a.seed));
  if (a.from == "prone" || a.from == "supine") {
    sim::place_lying_randomised(sim, a.from == "prone" ? sim::Lying::prone : sim::Lying::supine,
                                robot.standing_q_rad.data(), static_cast<std::uint64_t>(a.seed),
                                0.1, 0.15, 1.0);
  } else {
    sim.advance(0.5);
  }
  const double period_s = 1.0 / model.config().servo_rate_hz;
  sim::MotionTrace trace;
  trace.every_s = a.trace_s;
  trace.bodies_on_ground = a.trace_contacts;
  const sim::MotionRunResult r =
      sim::play_motion_in_sim(sim, m, period_s, a.settle_s, {},
                              a.trace_s > 0.0 ? sim::print_motion_trace : nullptr, &trace);
  std::printf("motion %s from %s (seed %lld): played %.3f s\n", m.name.c_str(), a.from.c_str(),
              a.seed, r.duration_s);
  std::printf(
      "end: trunk tilt %.1f deg, trunk height %.3f m, %d foot and %d other contact points\n",
      r.final_tilt_rad * kDeg, r.final_trunk_height_m, r.final_foot_points, r.final_other_points);
  std::printf(
      "servos: peak torque %.0f %% of the limit (%s), %.3f s with a servo at the limit\n",
      100.0 * r.peak_torque_fraction,
      r.peak_torque_joint >= 0 ? model.joint(std::size_t(r.peak_torque_joint)).name.c_str() : "-",
      r.time_at_torque_limit_s);
  std::printf("standing: %s\n", r.standing ? "yes" : "no");
}

const capstep::tools::CommandRegistration kMotion{[](CLI::App& app) {
  auto* motion = app.add_subcommand("motion", "Keyframe motions (motions/*.yaml)");
  motion->require_subcommand(1);
  auto check_args = std::make_shared<MotionArgs>();
  auto* check = motion->add_subcommand("check", "Validate a motion file against the robot model");
  check->add_option("file", check_args->motion, "Motion file (or a name in motions/)")->required();
  check->add_option("--urdf", check_args->files.urdf, "Robot URDF")->capture_default_str();
  check->add_option("--robot-config", check_args->files.robot_config, "Robot config")
      ->capture_default_str();
  check->callback([check_args] { run_check(*check_args); });

  auto play_args = std::make_shared<MotionArgs>();
  auto* play = motion->add_subcommand("play", "Play a motion on the robot");
  play->add_option("name", play_args->motion, "Motion name in motions/ (or a file)")->required();
  play->add_option("--hw", play_args->hw,
                   "sim (lockstep ODE), hil (the drivers on emulated devices) or real")
      ->check(CLI::IsMember({"sim", "hil", "real"}))
      ->capture_default_str();
  play->add_option("--hardware", play_args->hardware,
                   "real: the hardware file (config/hardware.yaml, docs/robot.md)");
  play->add_option("--from", play_args->from, "Start: standing, prone or supine (sim)")
      ->check(CLI::IsMember({"standing", "prone", "supine"}))
      ->capture_default_str();
  play->add_option("--seed", play_args->seed, "Simulation seed (and the lying posture's)")
      ->check(CLI::Range(0LL, 1LL << 62))
      ->capture_default_str();
  play->add_option("--settle", play_args->settle_s, "Seconds held after the last keyframe")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  play->add_option("--trace", play_args->trace_s,
                   "Print the ground truth every this many seconds (0: not)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  play->add_flag("--trace-contacts", play_args->trace_contacts,
                 "With --trace: list the bodies touching the ground");
  play->add_option("--urdf", play_args->files.urdf, "Robot URDF")->capture_default_str();
  play->add_option("--robot-config", play_args->files.robot_config, "Robot config")
      ->capture_default_str();
  play->add_option("--sim-config", play_args->files.sim_config, "Simulator config")
      ->capture_default_str();
  play->add_option("--actuation-config", play_args->files.actuation_config,
                   "Compliant actuation config (real)")
      ->capture_default_str();
  play->callback([play_args] { run_play(*play_args); });
}};

}  // namespace
