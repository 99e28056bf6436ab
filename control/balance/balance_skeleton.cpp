#include "control/balance/balance_skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace capstep::control {
namespace {

// The shipped robot's choices the new robot's are scaled from (config/balance.yaml).
constexpr double kShippedOmegaT = 3.96 * 0.43;  // omega x open_loop_step_time
constexpr double kShippedMinStepTimeOmega = 3.96 * 0.15;
constexpr double kSwayOfDelta = 0.06 / 0.08;      // sway_amplitude / delta
constexpr double kStepHeightOfLeg = 0.03 / 0.57;  // step_height / leg_height
constexpr double kSagittalOfFoot = 0.06 / 0.22;   // sagittal_max_step / foot length
constexpr double kMaxStepShare = 0.45;            // of the legs' lateral reach beyond the hip width

}  // namespace

std::string make_balance_skeleton(const RobotGeometry& g, const std::string& urdf_path) {
  const double delta = 0.5 * g.hip_width_m;
  const double T = kShippedOmegaT / g.omega;
  const double alpha = delta / std::cosh(0.5 * g.omega * T);
  const double min_step = std::ceil((g.foot_width_m + 0.01) * 1000.0 - 1e-3) / 1000.0;  // mm up
  const double max_step =
      std::floor((g.hip_width_m + kMaxStepShare * (g.max_lateral_step_m - g.hip_width_m)) *
                 1000.0) /
      1000.0;
  const double nominal = std::clamp(g.hip_width_m, min_step, max_step);
  const double energy_scale = std::pow(g.omega * delta / (3.96 * 0.08), 2.0);
  std::ostringstream y;
  y.precision(4);
  y << "# capstep balance configuration written by `capstep init` from " << urdf_path << ".\n"
    << "# Geometric values from the model in its standing pose (trunk upright); timing scaled "
       "from\n"
    << "# the shipped robot by omega (the same omega T); alpha and delta: `capstep identify`.\n"
    << "# Keys and maths: docs/capture_steps.md; the derivation: docs/your-robot.md.\n"
    << "mode: timing_step\n"
    << "startup_open_loop_steps: 2\n\n"
    << "controller:\n"
    << "  omega: " << g.omega << "   # sqrt(g / h), h = " << g.com_height_m
    << " m: the CoM above the soles, standing pose\n"
    << "  identified_c: 0.0   # capstep identify fits it\n"
    << "  identified_pivot: 0.0   # m, p of the same fit\n"
    << "  alpha: " << alpha
    << "   # delta / cosh(omega T / 2): the LIP's apex for a step of T (identify measures it)\n"
    << "  delta: " << delta << "   # half the hip width (" << g.hip_width_m
    << " m, the hip frames' distance); identify measures it\n"
    << "  open_loop_step_time: " << T << "   # s, " << kShippedOmegaT
    << " / omega: the shipped robot's omega T\n"
    << "  nominal_step_size: " << nominal << "   # the hip width\n"
    << "  crossing_wait_time: " << T << "   # s, the open-loop step time\n"
    << "  max_step_time: 1.0\n"
    << "  min_step_size: " << min_step << "   # the foot width (" << g.foot_width_m
    << " m, its collision geometry) + 1 cm\n"
    << "  max_step_size: " << max_step << "   # hip width + " << kMaxStepShare
    << " of the straight legs' splay at leg height (" << g.max_lateral_step_m << " m at most)\n"
    << "  zmp_limit: 0.0\n\n"
    << "learner:\n"
    << "  y_min: " << -0.6 * delta << "   # m, -0.6 delta\n"
    << "  y_max: " << max_step << "   # m, max_step_size\n"
    << "  y_nodes: 41\n  ydot_min: -1.0\n  ydot_max: 1.0\n  ydot_nodes: 41\n  eta: 0.2\n"
    << "  max_correction: " << 0.25 * delta << "   # m, delta / 4 (the shipped 0.02 of 0.08)\n"
    << "  max_error: " << 0.625 * delta << "   # m, 0.625 delta (the shipped 0.05 of 0.08)\n"
    << "  update_mode: per_cell\n  record_from_phase: 0.0\n"
    << "  disturbance_energy: " << 0.025 * energy_scale
    << "   # J/kg, the shipped 0.025 scaled by (omega delta)^2\n"
    << "  table: learned_steps.txt\n\n"
    << "gait:\n"
    << "  hip_width: " << g.hip_width_m << "   # m, between the hip frames (hip pitch joints)\n"
    << "  leg_height: " << g.leg_height_m
    << "   # m, hip frame to sole, standing pose (straight leg: " << g.straight_leg_m << " m)\n"
    << "  step_height: " << kStepHeightOfLeg * g.leg_height_m
    << "   # m, leg_height x the shipped 0.03 / 0.57\n"
    << "  sway_amplitude: " << kSwayOfDelta * delta
    << "   # m, 0.75 delta (the shipped 0.06 of 0.08)\n"
    << "  min_step_time: " << kShippedMinStepTimeOmega / g.omega
    << "   # s, the shipped 0.15 s scaled by omega\n"
    << "  max_step_time: 0.8\n"
    << "  touchdown_hysteresis: 0.005\n  early_touchdown_phase: 0.6\n  lift_start_phase: 0.0\n"
    << "  sagittal_gain: 0.5\n"
    << "  sagittal_max_step: " << kSagittalOfFoot * g.foot_length_m << "   # m, foot length ("
    << g.foot_length_m << " m) x the shipped 0.06 / 0.22\n"
    << "  sagittal_position_gain: 0.1\n  trunk_lean: 0.0\n  step_rate_filter_s: 0.0\n"
    << "  # The pendulum's own orbit between the exchanges, the support leg held from the lift: "
       "the\n"
    << "  # body swings over the stance ankle as the controller's pendulum does, so identify "
       "finds\n"
    << "  # an apex (with sine/sway the second robot's CoM never turns within a step).\n"
    << "  sway_profile: lip\n  single_support: hold\n"
    << "\n# Walking: commanded velocities are clamped to these and reached at these accelerations.\n"
    << "walk:\n  max_forward_speed: 0.1\n  max_sideways_speed: 0.03\n  max_turn_rate: 0.3\n"
    << "  max_acceleration: 0.1\n  max_angular_acceleration: 0.5\n";
  return y.str();
}

std::string make_actuation_skeleton(const std::vector<std::string>& servo_models) {
  struct Row {
    const char* model;
    int gain;
    double stall_a;
  };
  // Stall currents at 12 V (ROBOTIS e-manual); gains: the shipped robot's.
  static constexpr Row kRows[] = {{"MX-106-2.0", 6000, 5.2},
                                  {"MX-64-2.0", 850, 4.1},
                                  {"MX-28-2.0", 850, 1.4},
                                  {"XM540-W270", 850, 4.4}};
  std::ostringstream y;
  y << "# capstep compliant actuation config written by `capstep init`: every joint stiff, no\n"
    << "# feed-forward (docs/actuation.md says how to make the legs compliant).\n"
    << "mode: position_substitution\ngravity_scale: 1.0\nlimp_stiffness_below: 0.02\n"
    << "goal_current_margin_nm: 0.5\nsingle_support_share: 0.9\n\nservo_models:\n";
  for (const auto& m : servo_models) {
    for (const Row& r : kRows) {
      if (m != r.model) continue;
      y << "  " << r.model << ": {position_p_gain: " << r.gain << ", stall_current_a: " << r.stall_a
        << ", stand: 1.0, stance: 1.0, swing: 1.0, double_support: 1.0, feed_forward: false}\n";
    }
  }
  y << "\njoints: {}\n";
  return y.str();
}

}  // namespace capstep::control
