// `capstep identify`: the paper's identification of the lateral gait parameters. The simulated
// robot steps on the spot with the open-loop gait (fixed step time and step size); alpha and delta
// are the averages of the measured CoM at the step apex and at the support exchange
// (control/balance/alpha_delta_identifier.hpp). Prints them and writes them into the balance
// config (comments and all other lines kept).
//
// The CoM is measured the way the controller measures it: the robot's own cycle
// (control/cycle/robot_cycle.hpp) runs on the simulated sensors, with the IMU attitude estimate and
// the kinematics rotated about the support foot.
//
// It also fits the single-support dynamics ydd = C (y - p) to whole steps
// (control/balance/lateral_trajectory_fit.hpp) on the robot's estimate and on the simulator's
// truth, and writes C as identified_c where the estimate's fit is a pendulum (C > 0, R^2 >= 0.8).
//
// `--step-sizes` walks the open loop once per commanded step size instead and fits the measured
// landing and apex against it (control/balance/step_size_response.hpp): the learner's rule assumes
// the LIP's answer, a larger step giving a larger apex. Nothing is written then.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/alpha_delta_identifier.hpp"
#include "control/balance/balance_config.hpp"
#include "control/balance/balance_model_check.hpp"
#include "control/balance/lateral_dynamics_fit.hpp"
#include "control/balance/lateral_trajectory_fit.hpp"
#include "control/balance/step_size_response.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "control/model/robot_model.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulation.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

using capstep::tools::data_file;

struct IdentifyArgs {
  double duration_s = 20.0;
  double settle_s = 0.5;
  int skip_steps = 8;
  std::string urdf = data_file("models/teensize.urdf");
  std::string robot_config = data_file("config/robot.yaml");
  std::string sim_config = data_file("config/sim.yaml");
  std::string balance_config = data_file("config/balance.yaml");
  std::string actuation_config = data_file("config/actuation.yaml");
  long long seed = -1;
  bool dry_run = false;
  bool force = false;
  std::string trace;               // per-cycle CSV
  std::vector<double> step_sizes;  // [m] sweep of the commanded step size; empty: identify
};

// One open-loop walk: what identify measures, and where the feet landed.
struct OpenLoopWalk {
  capstep::control::AlphaDeltaEstimate estimate;
  capstep::control::LateralDynamics dynamics;        // per-sample second difference
  capstep::control::LateralTrajectory trajectory;    // whole steps, the robot's estimate
  capstep::control::LateralTrajectory true_trajectory;  // whole steps, the simulator's truth
  capstep::control::RunningStats landed;  // |swing sole y| in the support frame at each exchange
  bool fell = false;
  double fell_after_s = 0.0;  // of stepping
  std::uint64_t steps = 0;
};

OpenLoopWalk walk_open_loop(const IdentifyArgs& a, const capstep::control::RobotModel& model,
                            const capstep::control::BalanceConfig& bc,
                            const capstep::sim::SimConfig& sim_cfg) {
  using namespace capstep;
  using namespace capstep::control;
  // The robot's own cycle through the simulated hardware, as `capstep run` and `capstep push`
  // see the robot (IMU samples at the IMU's rate, flagged fresh or stale, servo readings in
  // device units): the CoM is measured exactly as the controller measures it (IMU attitude,
  // kinematics rotated about the support foot).
  sim::LockstepRig rig(model, bc, load_actuation_config(a.actuation_config, model), sim_cfg,
                       sim_cfg.seed);
  const sim::Simulation& sim = rig.simulation();
  const RobotCycle& cycle = rig.cycle();
  const ModelLegIk& ik = cycle.leg_ik();
  AlphaDeltaIdentifier id(a.skip_steps);
  // The CoM velocity is low-passed (kinematics.com_vel_filter_tau_s): leave out three time
  // constants after each exchange, where the filter still carries the jump of the frame.
  const double guard_s = 3.0 * model.config().kinematics.com_vel_filter_tau_s;
  LateralDynamicsFit dynamics(static_cast<std::size_t>(std::lround(guard_s / rig.period_s())));
  // The trajectory fit uses positions only: it leaves out the touchdown's impact (20 ms).
  const auto traj_guard = static_cast<std::size_t>(std::lround(0.02 / rig.period_s()));
  LateralTrajectoryFit trajectory(traj_guard), true_trajectory(traj_guard);
  OpenLoopWalk walk;

  std::FILE* trace = nullptr;
  if (!a.trace.empty()) {
    trace = std::fopen(a.trace.c_str(), "w");
    if (!trace) throw std::runtime_error(a.trace + ": cannot create the trace file");
    std::fprintf(trace,
                 "t,support_sign,phase,y,ydot,T,step_size,case,com_world_y,tilt,fall,swing_sole_y,"
                 "swing_sole_z,swing_err_y,swing_err_z,support_err_y,support_err_z,true_y,true_ydot,roll,true_roll,fk_roll\n");
  }
  // Stand (the estimator converges), then step open-loop.
  const double t_walk = sim.time_s() + a.settle_s;
  while (sim.time_s() < t_walk) rig.step();
  rig.cycle().set_walking(true);
  const double t_end = sim.time_s() + a.duration_s;
  while (sim.time_s() < t_end) {
    const SteppingGait& gait = cycle.balance().gait();
    const std::array<FootTarget, 2> target{gait.foot(GaitLeg::left), gait.foot(GaitLeg::right)};
    // The two halves of the period: the trace reads ground truth at the frame's time.
    const CycleRecord& r = rig.sense();
    const int l = r.support_sign;
    id.observe(l * double{r.y_m}, l * double{r.ydot_m_s}, r.t_s);
    if (id.steps() >= static_cast<std::uint64_t>(a.skip_steps)) {
      const bool single = double{r.phase} >= bc.gait.lift_start_phase;
      dynamics.observe(l * double{r.y_m}, l * double{r.ydot_m_s}, r.t_s, single);
      trajectory.observe(l * double{r.y_m}, r.t_s, single);
      true_trajectory.observe(l * rig.true_lateral_state().y_m, r.t_s, single);
    }
    if (r.flags & kCycleExchanged) {
      // This cycle's kinematics are the last of the old support: the swing sole has landed.
      if (id.steps() >= static_cast<std::uint64_t>(a.skip_steps))
        walk.landed.add(std::abs(cycle.support().swing_sole_in_support.y()));
      id.support_exchanged();
      dynamics.support_exchanged();
      trajectory.support_exchanged();
      true_trajectory.support_exchanged();
    }
    if (trace) {
      // Sole tracking error (measured minus the gait's target of the previous cycle, trunk frame):
      // [0] swing, [1] support.
      const Foot foot = l > 0 ? Foot::right : Foot::left;
      const KinematicsData& kin = cycle.kinematics();
      Eigen::Vector3d err[2];
      for (int k = 0; k < 2; ++k) {
        const Foot f = k == 0 ? other(foot) : foot;
        const GaitLeg g = f == Foot::left ? GaitLeg::left : GaitLeg::right;
        const auto& p = target[static_cast<std::size_t>(g)].p_hip_sole;
        const Eigen::Vector3d want = ik.leg(g).hip_in_trunk + Eigen::Vector3d(p[0], p[1], p[2]);
        err[k] = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(f))].p - want;
      }
      const sim::GroundTruth gt = sim.ground_truth();
      const Eigen::Matrix3d R_wt = gt.X_world_trunk.rotation();
      // The trunk's attitude if the support sole were flat on the ground (kinematics alone).
      const Eigen::Matrix3d R_st =
          kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(foot))].R.transpose();
      const Eigen::Vector3d& swing = cycle.support().swing_sole_in_support;
      // Ground truth of the CoM relative to the gait's support sole (not mirrored), beside the
      // robot's own estimate (y, ydot).
      const sim::LateralState truth = rig.true_lateral_state();
      std::fprintf(
          trace,
          "%.4f,%d,%.4f,%.5f,%.5f,%.4f,%.4f,%s,%.5f,%.4f,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,"
          "%.5f,%.5f,%.5f,%.5f\n",
          r.t_s, l, double{r.phase}, double{r.y_m}, double{r.ydot_m_s}, double{r.T_s},
          double{r.step_size_m}, to_string(static_cast<CaptureStepCase>(r.controller_case)),
          gt.com_in_world.y(), gt.trunk_tilt_rad, static_cast<int>(sim.fall()), swing.y(),
          swing.z(), err[0].y(), err[0].z(), err[1].y(), err[1].z(), truth.y_m, truth.ydot_m_s,
          double{r.roll_rad}, std::atan2(R_wt(2, 1), R_wt(2, 2)),
          std::atan2(R_st(2, 1), R_st(2, 2)));
    }
    rig.actuate();
    if (rig.fell()) {
      walk.fell = true;
      walk.fell_after_s = sim.time_s() - t_walk;
      break;
    }
  }
  if (trace) std::fclose(trace);
  walk.estimate = id.estimate();
  walk.dynamics = dynamics.result();
  walk.trajectory = trajectory.result();
  walk.true_trajectory = true_trajectory.result();
  walk.steps = id.steps();
  return walk;
}

struct IdentifySetup {
  capstep::sim::SimConfig sim;
  capstep::control::RobotModel model;
  capstep::control::BalanceConfig balance;
};

IdentifySetup load_setup(const IdentifyArgs& a) {
  using namespace capstep;
  sim::SimConfig sim_cfg = sim::load_sim_config(a.sim_config);
  if (a.seed >= 0) sim_cfg.seed = static_cast<std::uint64_t>(a.seed);
  sim_cfg.validate();
  control::RobotModel model = control::RobotModel::load(a.urdf, a.robot_config);
  control::BalanceConfig bc = control::load_balance_config(a.balance_config, model);
  bc.mode = control::BalanceMode::open_loop;
  return {sim_cfg, std::move(model), bc};
}

void run_identify(const IdentifyArgs& a) {
  using namespace capstep;
  using namespace capstep::control;
  const IdentifySetup setup = load_setup(a);
  const BalanceConfig& bc = setup.balance;
  const OpenLoopWalk walk = walk_open_loop(a, setup.model, bc, setup.sim);
  if (walk.fell) {
    std::fprintf(stderr,
                 "capstep identify: the robot fell after %.2f s of open-loop stepping (%llu "
                 "steps); nothing written. Check %s (controller.nominal_step_size; gait: "
                 "sway_amplitude, step_height, open_loop_step_time).\n",
                 walk.fell_after_s, static_cast<unsigned long long>(walk.steps),
                 a.balance_config.c_str());
    throw tools::ExitCode{3};
  }
  const AlphaDeltaEstimate& e = walk.estimate;
  std::printf(
      "open-loop stepping: %.1f s simulated, %llu steps (first %d skipped), step time "
      "%.3f +- %.3f s\n",
      a.duration_s, static_cast<unsigned long long>(walk.steps), a.skip_steps, e.step_time.mean,
      e.step_time.stddev());
  std::printf("apex:     %llu samples, alpha = %.4f m (std %.4f)\n",
              static_cast<unsigned long long>(e.apex.n), e.alpha, e.apex.stddev());
  std::printf(
      "exchange: %llu samples, delta = %.4f m (leaving foot %.4f std %.4f, new foot %.4f "
      "std %.4f)\n",
      static_cast<unsigned long long>(e.delta_out.n), e.delta, e.delta_out.mean,
      e.delta_out.stddev(), e.delta_in.mean, e.delta_in.stddev());
  std::printf("landing:  %llu steps, feet %.4f m apart (std %.4f) for a commanded %.4f m\n",
              static_cast<unsigned long long>(walk.landed.n), walk.landed.mean,
              walk.landed.stddev(), bc.controller.nominal_step_size);
  const LateralTrajectory& d = walk.trajectory;
  const LateralTrajectory& dt = walk.true_trajectory;
  const LateralDynamics& dd = walk.dynamics;
  const double w2 = bc.controller.omega_gravity * bc.controller.omega_gravity;
  std::printf(
      "single support: ydd = C (y - p) fitted to whole steps: C = %+.1f 1/s^2, p = %.4f m, "
      "R^2 = %.2f (%llu steps, residual %.1f mm); the pendulum of the model's CoM height has "
      "C = g/h = %+.1f 1/s^2, p = 0\n",
      d.c_1_s2, d.pivot_m, d.r2, static_cast<unsigned long long>(d.segments),
      1e3 * d.rms_residual_m, w2);
  std::printf("  the simulator's true CoM: C = %+.1f 1/s^2, p = %.4f m, R^2 = %.2f\n", dt.c_1_s2,
              dt.pivot_m, dt.r2);
  std::printf("  per-sample second difference: C = %+.1f 1/s^2, p = %.4f m, R^2 = %.2f\n",
              dd.k_1_s2, dd.centre_m, dd.r2);
  if (d.segments > 0 && d.c_1_s2 < 0.0)
    std::printf(
        "  C < 0: the CoM is carried along the gait's sway, not falling away from the foot like "
        "the controller's pendulum (docs/capture_steps.md, \"Known problems\")\n");
  if (e.apex.n < 4 || e.delta_out.n < 4 || !(e.delta > e.alpha) || !(e.alpha > 0.0)) {
    std::fprintf(stderr,
                 "capstep identify: no usable periodic lateral oscillation (need apex and "
                 "exchange samples with delta > alpha > 0); nothing written. Run longer "
                 "(--duration) or increase gait.sway_amplitude in %s.\n",
                 a.balance_config.c_str());
    throw tools::ExitCode{4};
  }
  CaptureStepParams measured = bc.controller;
  measured.alpha = e.alpha;
  measured.delta = e.delta;
  const double tau = nominal_half_step_time(measured);
  std::printf("LIP nominal step 2 tau = %.3f s with omega = %.3f 1/s (measured %.3f s)\n", 2 * tau,
              bc.controller.omega, e.step_time.mean);
  // The LIP's nominal foot-to-foot step is 2 delta; outside the controller's step limits the
  // identified orbit cannot be walked by the capture-step controller.
  const CaptureStepParams& cp = bc.controller;
  const bool consistent = 2 * e.delta >= cp.min_step_size && 2 * e.delta <= cp.max_step_size;
  if (!consistent) {
    std::fprintf(
        stderr,
        "capstep identify: the identified nominal step 2 delta = %.4f m lies outside "
        "[min_step_size, max_step_size] = [%.4f, %.4f] m of %s: the feet do not land "
        "where the gait puts them (compare --trace swing_sole_y with step_size).%s\n",
        2 * e.delta, cp.min_step_size, cp.max_step_size, a.balance_config.c_str(),
        a.force ? " Writing anyway (--force)." : " Nothing written (--force writes anyway).");
    if (!a.force && !a.dry_run) throw tools::ExitCode{5};
  }
  if (a.dry_run) {
    std::printf("--dry-run: %s not changed\n", a.balance_config.c_str());
    return;
  }
  // C is written only where the fit found a pendulum (C > 0, R^2 >= kPendulumFitMinR2);
  // otherwise 0, and the controller keeps omega = sqrt(g/h).
  const double c_written =
      d.segments > 0 && d.c_1_s2 > 0.0 && d.r2 >= kPendulumFitMinR2 ? d.c_1_s2 : 0.0;
  const double pivot_written = c_written > 0.0 ? d.pivot_m : 0.0;
  write_identified(a.balance_config, e.alpha, e.delta, c_written, pivot_written);
  std::printf(
      "wrote alpha = %.4f, delta = %.4f, identified_c = %.2f, identified_pivot = %.4f to %s\n",
      e.alpha, e.delta, c_written, pivot_written, a.balance_config.c_str());
  if (!(c_written > 0.0))
    std::printf("  no pendulum fitted (C <= 0 or R^2 below %.1f): the controller keeps sqrt(g/h)\n",
                kPendulumFitMinR2);
}

// The commanded step size against the measured landing and apex (the learner's premise).
void run_step_size_sweep(const IdentifyArgs& a) {
  using namespace capstep;
  using namespace capstep::control;
  IdentifySetup setup = load_setup(a);
  const CaptureStepParams& cp = setup.balance.controller;
  for (const double S : a.step_sizes) {
    if (S >= cp.min_step_size && S <= cp.max_step_size) continue;
    char v[32];
    std::snprintf(v, sizeof v, "%.4f", S);
    throw std::invalid_argument(std::string("--step-sizes: ") + v +
                                " m lies outside [controller.min_step_size, max_step_size] of " +
                                a.balance_config + "; choose sizes inside or widen the limits");
  }
  if (*std::min_element(a.step_sizes.begin(), a.step_sizes.end()) ==
      *std::max_element(a.step_sizes.begin(), a.step_sizes.end()))
    throw std::invalid_argument("--step-sizes: give at least two different step sizes for a slope");
  std::printf(
      "open-loop stepping at %zu commanded step sizes, %.1f s each (first %d steps skipped), "
      "step time %.3f s:\n",
      a.step_sizes.size(), a.duration_s, a.skip_steps, cp.open_loop_step_time);
  std::printf("  commanded S [m]  landed [m]  alpha [m]  delta [m]\n");
  std::vector<double> s_ok, landed, alpha, fitted_c;
  std::size_t falls = 0;
  for (const double S : a.step_sizes) {
    setup.balance.controller.nominal_step_size = S;
    const OpenLoopWalk w = walk_open_loop(a, setup.model, setup.balance, setup.sim);
    const AlphaDeltaEstimate& e = w.estimate;
    if (w.fell) {
      ++falls;
      std::printf("  %15.4f  fell after %.2f s of stepping\n", S, w.fell_after_s);
      continue;
    }
    if (e.apex.n < 4 || w.landed.n < 4 || !(e.alpha > 0.0)) {
      std::printf("  %15.4f  no usable oscillation\n", S);
      continue;
    }
    std::printf("  %15.4f  %10.4f  %9.4f  %9.4f\n", S, w.landed.mean, e.alpha, e.delta);
    s_ok.push_back(S);
    landed.push_back(w.landed.mean);
    alpha.push_back(e.alpha);
    if (w.trajectory.segments > 0 && w.trajectory.c_1_s2 > 0.0)
      fitted_c.push_back(w.trajectory.c_1_s2);
  }
  const std::size_t n = s_ok.size();
  if (n < 2 || *std::min_element(s_ok.begin(), s_ok.end()) ==
                   *std::max_element(s_ok.begin(), s_ok.end())) {
    std::fprintf(stderr,
                 "capstep identify: fewer than two step sizes walked without a fall; no slope. "
                 "Choose step sizes closer to controller.nominal_step_size (%.4f m in %s).\n",
                 cp.nominal_step_size, a.balance_config.c_str());
    throw tools::ExitCode{falls == a.step_sizes.size() ? 3 : 4};
  }
  // Slope and standard error, or the slope alone when two points leave no residual.
  const auto print_fit = [](const char* what, const LineFit& f, const char* expected) {
    if (std::isfinite(f.slope_se))
      std::printf("%s slope %+.2f +- %.2f (%s)\n", what, f.slope, f.slope_se, expected);
    else
      std::printf("%s slope %+.2f (%s)\n", what, f.slope, expected);
  };
  const LineFit fl = fit_line(s_ok.data(), landed.data(), n);
  const LineFit fa = fit_line(s_ok.data(), alpha.data(), n);
  const double lip = lip_apex_per_step_size(cp.omega, cp.open_loop_step_time);
  char lip_text[64];
  std::snprintf(lip_text, sizeof lip_text, "the controller's LIP: %+.2f", lip);
  print_fit("landed per commanded step:", fl, "the feet where the gait puts them: +1");
  print_fit("alpha per commanded step: ", fa, lip_text);
  // The LIP's apex answers the step the feet took; fitted where the landings differ at all.
  if (*std::max_element(landed.begin(), landed.end()) >
      *std::min_element(landed.begin(), landed.end()))
    print_fit("alpha per landed step:    ", fit_line(landed.data(), alpha.data(), n), lip_text);
  // The apex slope of the pendulum fitted to this robot (the median C of the walks that found
  // one), at the open loop's step time.
  if (fitted_c.size() == n) {
    std::sort(fitted_c.begin(), fitted_c.end());
    const double c_med = fitted_c[n / 2];
    std::printf("the fitted pendulum (median C = %.1f 1/s^2) gives an apex slope of %+.2f\n", c_med,
                lip_apex_per_step_size(std::sqrt(c_med), cp.open_loop_step_time));
  } else {
    std::printf("the fit found no pendulum (C > 0) in %zu of %zu walks: no fitted apex slope\n",
                n - fitted_c.size(), n);
  }
  if (std::isfinite(fa.slope_se) && fa.slope + 2.0 * fa.slope_se < lip)
    std::printf(
        "  the apex answers the commanded step less than the LIP says (by more than two standard "
        "errors): the learner's rule reads an apex beyond alpha as a step too large, and the "
        "step size is its only lever (docs/capture_steps.md)\n");
  std::printf("--step-sizes: %s not changed\n", a.balance_config.c_str());
}

const capstep::tools::CommandRegistration kIdentify{[](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "identify",
      "Find alpha and delta from open-loop stepping in the simulation (paper's method)");
  auto args = std::make_shared<IdentifyArgs>();
  cmd->add_option("--duration", args->duration_s, "Simulated seconds of stepping")
      ->check(capstep::tools::finite_in(1.0, 3600.0, "s"))
      ->capture_default_str();
  cmd->add_option("--skip-steps", args->skip_steps, "Steps ignored while the sway builds up")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--urdf", args->urdf, "Robot URDF")->capture_default_str();
  cmd->add_option("--robot-config", args->robot_config, "Robot config")->capture_default_str();
  cmd->add_option("--sim-config", args->sim_config, "Simulator config")->capture_default_str();
  cmd->add_option("--config", args->balance_config, "Balance config to read and update")
      ->capture_default_str();
  cmd->add_option("--actuation-config", args->actuation_config, "Compliant actuation config")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Simulation seed (default: sim config)")
      ->check(CLI::Range(0LL, 1LL << 62));
  cmd->add_option("--trace", args->trace, "Write a per-cycle CSV of the run to this file");
  cmd->add_flag("--force", args->force, "Write even if 2 delta lies outside the step limits");
  cmd->add_flag("--dry-run", args->dry_run, "Print the result without writing the config");
  cmd->add_option("--step-sizes", args->step_sizes,
                  "Walk the open loop at each of these commanded step sizes [m], comma-separated, "
                  "and fit landing and apex against them; writes nothing")
      ->delimiter(',')
      ->check(capstep::tools::finite_in(0.0, 1.0, "m"));
  cmd->callback([args] {
    if (!args->step_sizes.empty() && !args->trace.empty())
      throw CLI::ValidationError("--trace", "one trace per run: not with --step-sizes");
    if (args->step_sizes.empty())
      run_identify(*args);
    else
      run_step_size_sweep(*args);
  });
}};

}  // namespace
