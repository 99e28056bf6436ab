// `capstep field-heading`: measures the field's heading for the localization's compass
// observation (control/localization/field_heading.hpp): the robot stands facing a known
// direction on the field and the attitude estimator's heading is averaged. Runs on the lockstep
// simulation (the robot facing its world's x axis); the value goes into config/localization.yaml
// `compass.field_heading_deg`.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "control/balance/balance_config.hpp"
#include "control/localization/field_heading.hpp"
#include "control/model/robot_model.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/sim_config.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

using namespace capstep;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct FieldHeadingArgs {
  tools::RobotFiles files;
  double duration_s = 5.0;
  double settle_s = 1.0;
  double facing_deg = 0.0;
};

void run_field_heading(const FieldHeadingArgs& a) {
  const control::RobotModel model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  const control::BalanceConfig balance = control::load_balance_config(a.files.balance_config);
  const sim::SimConfig sim_cfg = sim::load_sim_config(a.files.sim_config);
  sim::LockstepRig rig(model, balance, sim_cfg, sim_cfg.seed);
  // The estimator initialises from the first resting samples; its heading settles after that.
  for (long i = 0; i < rig.periods(a.settle_s); ++i) rig.step();
  control::FieldHeadingCalibration calibration;
  for (long i = 0; i < rig.periods(a.duration_s); ++i) {
    rig.step();
    if (rig.cycle().attitude().initialised) calibration.add(rig.cycle().attitude().heading_rad);
  }
  if (calibration.samples() == 0) {
    std::fprintf(stderr,
                 "capstep field-heading: the attitude estimator never initialised; check "
                 "the IMU in the robot config\n");
    throw tools::ExitCode{2};
  }
  const double heading = calibration.field_heading_rad(a.facing_deg / kRadToDeg);
  std::printf(
      "field heading %.2f deg (spread %.2f deg over %llu readings, robot facing %.1f deg "
      "in the field)\nset compass.field_heading_deg: %.2f in config/localization.yaml\n",
      heading * kRadToDeg, calibration.spread_rad() * kRadToDeg,
      static_cast<unsigned long long>(calibration.samples()), a.facing_deg, heading * kRadToDeg);
}

const tools::CommandRegistration kFieldHeading{[](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "field-heading",
      "Measure the field's heading for the localization's compass (simulated robot standing)");
  auto a = std::make_shared<FieldHeadingArgs>();
  cmd->add_option("--duration", a->duration_s, "Averaging time (s)")
      ->check(tools::finite_in(0.1, 600.0, "s"))
      ->capture_default_str();
  cmd->add_option("--facing-deg", a->facing_deg,
                  "The robot's heading in the field while measuring (0: towards the opponent goal)")
      ->check(tools::finite_in(-360.0, 360.0, "deg"))
      ->capture_default_str();
  tools::add_robot_file_options(cmd, a->files);
  cmd->callback([a] { run_field_heading(*a); });
}};

}  // namespace
