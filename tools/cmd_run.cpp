// `capstep run`: the robot process (tools/process/robot_process.hpp) on the embedded simulation
// (--hw sim, paced in real time), the emulated devices (--hw hil) or the robot (--hw real).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <thread>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_config.hpp"
#include "control/balance/balance_model_check.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "control/model/robot_model.hpp"
#include "rt/stop_signal.hpp"
#include "sim/actuation_check.hpp"
#include "sim/model_adapter.hpp"
#include "control/behavior/fall_config.hpp"
#include "control/motion/motion_file.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"
#include "tools/process/hardware_config.hpp"
#include "tools/process/hil_rig.hpp"
#include "tools/process/lifecycle.hpp"
#include "tools/process/localization_setup.hpp"
#include "tools/process/real_rig.hpp"
#include "tools/process/robot_process.hpp"
#include "tools/real_startup.hpp"

namespace {

using namespace capstep;

struct RunArgs {
  tools::RobotFiles files;
  std::string hw = "sim";
  std::string controller;  // empty: the config's mode
  tools::RobotProcessOptions process;
  int priority = 80;
  int cpu = -1;
  bool hil_unpinned = false;  // --hw hil: leave the loop and the servo emulator unpinned
  bool no_pushes = false;
  bool no_learn_persist = false;
  bool no_params = false;
  double rate_hz = 0.0;  // 0: the servo rate of config/robot.yaml
  tools::HilOptions hil;
  std::string hardware;  // --hw real: the hardware file
  std::string io_trace;  // --hw hil: the joined driver/emulator trace (CSV)
  bool fall_protect = false;  // sim: protective pose once the fall monitor sees a fall
  std::string fall_config = tools::data_file("config/falls.yaml");
  std::string protect_motion = tools::data_file("motions/fall_protect.yaml");
  std::string getup_prone, getup_supine;  // sim, with --fall-protect: the get-ups ("" = none)
  tools::LocalizationFiles localization{
      tools::data_file("config/field.yaml"), tools::data_file("config/localization.yaml"),
      tools::data_file("config/localization_run.yaml"),
      tools::data_file("config/perception.yaml")};
  bool localize = false, no_localize = false;  // override config/localization_run.yaml
};

/// The localization's start-up when it runs on this hardware (null: it does not), printed.
std::unique_ptr<tools::LocalizationSetup> start_localization(const RunArgs& a, bool simulation) {
  if (a.localize && a.no_localize) {
    std::fprintf(stderr, "capstep run: --localize and --no-localize contradict; give one\n");
    throw tools::ExitCode{2};
  }
  const control::LocalizationRunConfig run =
      control::load_localization_run_config(a.localization.run);
  if (!tools::localization_wanted(run, simulation, a.localize, a.no_localize)) return nullptr;
  auto setup = std::make_unique<tools::LocalizationSetup>(a.localization, simulation);
  const control::FieldPose& p = setup->run().start_pose;
  std::printf("localization at %.0f Hz from (%.2f m, %.2f m, %.0f deg) on the field: %s\n",
              setup->run().rate_hz, p.x_m, p.y_m, p.theta_rad * 180.0 / std::numbers::pi,
              simulation ? "leg odometry, the estimator's compass heading and simulated detections"
                         : "leg odometry and the estimator's compass heading (no vision yet)");
  return setup;
}

void run_real(RunArgs& a, const control::RobotModel& model,
              const control::ActuationConfig& actuation, control::RobotCycle& cycle,
              double rate_hz) {
  if (a.hardware.empty()) {
    std::fprintf(stderr, "capstep run: --hw real needs --hardware FILE (start from %s)\n",
                 tools::data_file("config/hardware.yaml").c_str());
    throw tools::ExitCode{2};
  }
  const tools::HardwareConfig hw = tools::load_hardware_config(a.hardware, model);
  tools::RobotProcessOptions& o = a.process;
  o.pushes = false;
  std::printf("capstep run: %s controller on the robot (%s), %.0f Hz, %.0f s\n",
              control::to_string(cycle.balance().config().mode), a.hardware.c_str(), rate_hz,
              o.duration_s);
  std::fflush(stdout);
  std::unique_ptr<tools::RealRig> rig = tools::start_real_robot(model, actuation, hw, "run");
  const double wire_s = rig->wire_time_per_cycle_s();
  if (wire_s > 0.8 / rate_hz)
    std::fprintf(stderr,
                 "capstep run: warning: one cycle's servo traffic takes %.2f ms on the wire of "
                 "the busiest bus at its baud rate, more than 80 %% of the %.2f ms cycle: on real "
                 "wires reads will be cut by the deadline; lower --rate or servo_rate_hz "
                 "(config/robot.yaml), or spread the servos over more buses in %s\n",
                 wire_s * 1e3, 1e3 / rate_hz, a.hardware.c_str());
  tools::LifecycleConfig lc;
  lc.limits = {hw.max_joint_velocity_rad_s, hw.max_joint_acceleration_rad_s2};
  lc.dof = model.dof();
  lc.standing_q_rad = model.standing_pose();
  lc.crouch_q_rad = hw.crouch_q_rad;
  lc.stand_s = hw.shutdown_stand_s;
  tools::Lifecycle lifecycle(lc);
  o.lifecycle = &lifecycle;
  const auto localization = start_localization(a, false);
  if (localization) localization->apply(o);
  const auto summary = tools::run_robot_process(rig->hardware(), cycle, nullptr, o);
  tools::print_summary(summary, "real");
  rig->print_counters();
}

void run(RunArgs& a) {
  const control::RobotModel model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  control::BalanceConfig balance = control::load_balance_config(a.files.balance_config, model);
  if (!a.controller.empty() && !control::parse_balance_mode(a.controller, balance.mode))
    throw std::invalid_argument("--controller " + a.controller +
                                ": use open_loop, timing, timing_step or timing_step_learning");
  const control::ActuationConfig actuation =
      control::load_actuation_config(a.files.actuation_config, model);
  control::RobotCycle cycle(model, balance, actuation);

  tools::RobotProcessOptions& o = a.process;
  o.pushes = !a.no_pushes;
  if (!a.no_params) {
    o.balance_file = a.files.balance_config;
    o.actuation_file = a.files.actuation_config;
  }
  o.urdf_path = a.files.urdf;
  const double rate_hz = a.rate_hz > 0.0 ? a.rate_hz : model.config().servo_rate_hz;
  o.loop.period_ns = static_cast<std::int64_t>(1e9 / rate_hz + 0.5);
  cycle.set_period(1.0 / rate_hz);
  o.loop.realtime = rt::RealtimeOptions::full(a.priority, a.cpu);
  o.loop.warmup_cycles = static_cast<std::uint64_t>(rate_hz);  // 1 s
  o.loop.stop_on_signal = true;
  if (!a.no_learn_persist && balance.mode == control::BalanceMode::timing_step_learning)
    o.learner_table = (std::filesystem::path(o.out_dir) / balance.learner_table).string();

  if (a.hw == "sim") {
    sim::SimConfig sim_config = sim::load_sim_config(a.files.sim_config);
    if (o.seed != 0) sim_config.seed = o.seed;
    // The simulated north turns with the field so the compass agrees with its calibration.
    const auto localization = start_localization(a, true);
    if (localization)
      sim_config.magnetometer.north_heading_rad = localization->simulated_north_rad(model);
    const sim::RobotDescription description = sim::describe_robot(model);
    auto simulation = std::make_unique<sim::Simulation>(description, sim_config);
    sim::check_actuation_gains(model, actuation, *simulation);
    simulation->reset(sim_config.seed);
    if (localization) {
      localization->place_in(*simulation);
      localization->apply(o);
    }
    sim::SimulatedHardware hw(*simulation,
                              {sim::Pacing::real_time, 1.0 / rate_hz});
    hw.configure();
    hw.activate();
    control::FallConfig falls;
    control::Motion protect;
    if (a.fall_protect) {
      falls = control::load_fall_config(a.fall_config);
      protect = control::load_motion(model, a.protect_motion);
      o.fall_config = &falls;
      o.protect_motion = &protect;
    }
    control::Motion getup_prone, getup_supine;
    if (!a.getup_prone.empty() || !a.getup_supine.empty()) {
      if (!a.fall_protect) {
        std::fprintf(stderr, "capstep run: --getup-prone/--getup-supine need --fall-protect (the "
                             "get-up follows the protective pose)\n");
        throw tools::ExitCode{2};
      }
      if (!a.getup_prone.empty()) {
        getup_prone = control::load_motion(model, a.getup_prone);
        o.getup_prone = &getup_prone;
      }
      if (!a.getup_supine.empty()) {
        getup_supine = control::load_motion(model, a.getup_supine);
        o.getup_supine = &getup_supine;
      }
    }
    std::printf("capstep run: %s controller on the embedded ODE simulation, %.0f Hz, %.0f s%s%s\n",
                control::to_string(balance.mode), rate_hz, o.duration_s,
                o.pushes ? ", random pushes" : "", a.fall_protect ? ", fall protection" : "");
    const auto summary = tools::run_robot_process(hw, cycle, simulation.get(), o);
    tools::print_summary(summary, "sim");
    std::printf("  outputs             %s (run_log.csv, run.mcap, summary.json, plots)\n", o.out_dir.c_str());
    return;
  }
  if (a.hw == "hil") {
    sim::SimConfig sim_config = sim::load_sim_config(a.files.sim_config);
    if (o.seed != 0) sim_config.seed = o.seed;
    o.pushes = false;  // the emulated devices' world is stepped by its own thread
    a.hil.io_trace = !a.io_trace.empty();
    if (!a.hil_unpinned) {
      // The loop and the servo bus emulator share one CPU (the last, unless --cpu names one):
      // each request is then served as soon as the loop blocks on its reply.
      if (a.cpu < 0)
        a.cpu = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) - 1;
      o.loop.realtime.cpu = a.cpu;
      a.hil.emulator_cpu = a.cpu;
    }
    if (a.hil.io_trace && !std::ofstream(a.io_trace)) {  // found now, not after the run
      std::fprintf(stderr,
                   "capstep run: --io-trace %s: cannot write there (missing folder or "
                   "permission); choose another path\n",
                   a.io_trace.c_str());
      throw tools::ExitCode{2};
    }
    // As in simulation: the emulated compass's north turns with the field's calibration.
    const auto localization = start_localization(a, false);
    if (localization)
      sim_config.magnetometer.north_heading_rad = localization->simulated_north_rad(model);
    tools::HilRig rig(model, sim_config, a.hil);
    std::printf("capstep run: %s controller through the real drivers on emulated devices (servos "
                "on %s, IMU on a CAN socket stand-in), %.0f Hz, %.0f s\n",
                control::to_string(balance.mode), rig.servo_port().c_str(), rate_hz,
                o.duration_s);
    o.world_falls = &rig.world_falls();  // the world resets itself: restart the controller too
    if (localization) localization->apply(o);
    const auto summary = tools::run_robot_process(rig.hardware(), cycle, nullptr, o);
    tools::print_summary(summary, "hil");
    rig.print_counters();
    if (!a.io_trace.empty()) rig.write_io_trace(a.io_trace);
    return;
  }
  run_real(a, model, actuation, cycle, rate_hz);
}

const tools::CommandRegistration kRun{[](CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run the robot process (default: on the embedded ODE "
                                        "simulation with random pushes and learning)");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("--hw", a->hw, "Hardware: sim (embedded ODE), hil (emulated devices), real")
      ->check(CLI::IsMember({"sim", "hil", "real"}))
      ->capture_default_str();
  cmd->add_option("--duration", a->process.duration_s, "Seconds to run (0: until Ctrl-C)")
      ->check(tools::finite_in(0.0, 1e7, "s"))
      ->capture_default_str();
  cmd->add_option("--controller", a->controller,
                  "open_loop, timing, timing_step or timing_step_learning (default: the config's)");
  cmd->add_flag("--no-pushes", a->no_pushes, "No demo pushes (simulation)");
  cmd->add_flag("--fall-protect", a->fall_protect,
                "sim: take a protective pose with low gains once a fall is seen "
                "(config/falls.yaml, motions/fall_protect.yaml); then the get-up if given, else "
                "the reset");
  cmd->add_option("--fall-config", a->fall_config, "Fall monitor config")->capture_default_str();
  cmd->add_option("--protect-motion", a->protect_motion, "Protective pose motion")
      ->capture_default_str();
  cmd->add_option("--getup-prone", a->getup_prone,
                  "sim, with --fall-protect: the get-up played once the robot lies on its front "
                  "(a motion file); upright after it, the robot walks on without a reset");
  cmd->add_option("--getup-supine", a->getup_supine,
                  "sim, with --fall-protect: the get-up played once the robot lies on its back");
  cmd->add_option("--rate", a->rate_hz, "Loop rate in Hz (default: the servo rate of the config)")
      ->check(tools::finite_in(10.0, 4000.0, "Hz"));
  cmd->add_option("--hardware", a->hardware,
                  "real: the hardware file (buses, CAN IMU, supply limits; config/hardware.yaml)");
  cmd->add_option("--baud", a->hil.baud, "hil: servo bus baud rate")->capture_default_str();
  cmd->add_flag("--wire-time", a->hil.model_wire_time,
                "hil: the emulator models wire time at the baud rate");
  cmd->add_option("--servo-line", a->hil.servo_transport,
                  "hil: servo bus line, socket (default) or pty (through the kernel's tty layer)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, sim::DxlTransport>{{"socket", sim::DxlTransport::socket},
                                                   {"pty", sim::DxlTransport::pty}}));
  cmd->add_flag("--hil-unpinned", a->hil_unpinned,
                "hil: do not pin the loop and the servo bus emulator to one CPU");
  cmd->add_option("--io-trace", a->io_trace,
                  "hil: write per-read timestamps of driver and emulator (CSV) to this file "
                  "after the run");
  cmd->add_option("--drop-status", a->hil.faults.drop_status,
                  "hil: fraction of status packets the emulator drops")
      ->check(tools::finite_in(0.0, 1.0, ""));
  cmd->add_option("--corrupt-bytes", a->hil.faults.corrupt_byte,
                  "hil: fraction of status bytes the emulator corrupts")
      ->check(tools::finite_in(0.0, 1.0, ""));
  cmd->add_option("--max-impulse", a->process.max_impulse_n_s, "Largest demo push |J| (N s)")
      ->check(tools::finite_in(0.0, 50.0, "N s"))
      ->capture_default_str();
  cmd->add_option("--stand", a->process.stand_s, "Standing time before stepping (s)")
      ->check(tools::finite_in(0.0, 60.0, "s"))
      ->capture_default_str();
  cmd->add_option("--priority", a->priority, "SCHED_FIFO priority of the loop (0: none)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  cmd->add_option("--cpu", a->cpu, "Pin the loop thread to this CPU (-1: no pinning)")
      ->check(CLI::Range(-1, 1023))
      ->capture_default_str();
  cmd->add_option("--seed", a->process.seed, "Seed of the simulation and the push schedule")
      ->capture_default_str();
  cmd->add_option("--out,-o", a->process.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--mcap", a->process.mcap_path,
                  "The MCAP log (default: <out>/run.mcap; docs/telemetry.md)");
  cmd->add_flag("!--no-mcap", a->process.mcap, "No MCAP log");
  cmd->add_option("--param-socket", a->process.param_socket,
                  "Unix socket of the live parameters for `capstep param` (default: "
                  "<out>/param.sock)");
  cmd->add_flag("--no-params", a->no_params, "No live parameters");
  cmd->add_option("--viz", a->process.viz_port,
                  "Serve the live stream for Foxglove (Foxglove WebSocket protocol) on this port "
                  "(default 8765 when given without one; 0: any free port; docs/observability.md)")
      ->expected(0, 1)
      ->default_str("8765")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--viz-address", a->process.viz_address,
                  "The live stream's IPv4 address (0.0.0.0: every interface, e.g. to watch the "
                  "robot from a laptop)")
      ->capture_default_str();
  cmd->add_flag("!--no-png", a->process.png, "Skip the PNG plots");
  cmd->add_flag("!--no-status", a->process.status_line, "No status line every second");
  cmd->add_flag("--no-learner-file", a->no_learn_persist,
                "Do not load/save the learned step corrections");
  cmd->add_flag("--localize", a->localize,
                "Run the localization (default: config/localization_run.yaml, on in simulation)");
  cmd->add_flag("--no-localize", a->no_localize, "Do not run the localization");
  cmd->add_option("--field-config", a->localization.field, "Soccer field")->capture_default_str();
  cmd->add_option("--localization-config", a->localization.localization,
                  "Particle-filter parameters")
      ->capture_default_str();
  cmd->add_option("--localization-run-config", a->localization.run,
                  "How the localization runs in the process (rate, start pose)")
      ->capture_default_str();
  cmd->add_option("--perception-config", a->localization.perception,
                  "sim: the simulated camera")
      ->capture_default_str();
  tools::add_robot_file_options(cmd, a->files);
  cmd->callback([a] { run(*a); });
}};

}  // namespace
