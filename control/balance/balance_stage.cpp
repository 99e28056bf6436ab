#include "control/balance/balance_stage.hpp"

#include <sstream>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace capstep::control {

BalanceStage::BalanceStage(const BalanceConfig& config, const LegIk& ik,
                           const std::array<std::array<int, 6>, 2>& leg_joints)
    : config_(config),
      ik_(ik),
      leg_joints_(leg_joints),
      learner_(config.learner, config.controller.alpha),
      gait_(config.gait) {
  const std::string err = validate(config.controller);
  if (!err.empty()) throw std::invalid_argument("balance controller: " + err);
  for (const auto& leg : leg_joints) {
    for (const int j : leg) {
      if (j < 0) throw std::invalid_argument("balance stage: negative leg joint index");
    }
  }
  reset(0.0, 1);
  have_time_ = false;
  // The gait's feet must be reachable by these legs: a leg_height or hip_width from another robot
  // would otherwise run with every target clamped.
  for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
    LegAngles q{};
    if (!ik_.solve(leg, gait_.foot(leg), q)) {
      std::ostringstream m;
      m << "balance config: the legs cannot reach the gait's standing feet (gait.leg_height = "
        << config.gait.leg_height << " m, hip_width = " << config.gait.hip_width
        << " m); use the hip-to-sole height of the robot's standing pose";
      throw std::invalid_argument(m.str());
    }
  }
}

// A push changes the CoM velocity within a few cycles (40 ms through the estimate's low-pass); an
// undisturbed step changes its LIP orbital energy slowly. Compare each sample's energy with the
// one 40 ms earlier in the same step.
void BalanceStage::watch_disturbance(double time, double ym, double ydm) noexcept {
  const double threshold = config_.learner.disturbance_energy;
  if (!(threshold > 0.0) || !std::isfinite(ym) || !std::isfinite(ydm)) return;
  const double w = config_.controller.omega, yp = ym - config_.controller.identified_pivot;
  const double e = 0.5 * ydm * ydm - 0.5 * w * w * yp * yp;
  constexpr double kWindow = 0.04;
  const std::size_t n = std::min(energy_count_, kEnergyHistory);
  for (std::size_t k = 1; k <= n; ++k) {
    const std::size_t i = (energy_count_ - k) % kEnergyHistory;
    if (time - energy_t_[i] >= kWindow) {
      if (std::abs(e - energy_e_[i]) > threshold) {
        learner_.disturbed();
        energy_count_ = 0;  // one push, one call: start the comparison again after it
        return;
      }
      break;
    }
  }
  energy_t_[energy_count_ % kEnergyHistory] = time;
  energy_e_[energy_count_ % kEnergyHistory] = e;
  ++energy_count_;
}

void BalanceStage::reset(double time, int support_sign) noexcept {
  gait_.reset(support_sign);
  learner_.reset_step();
  last_time_ = time;
  have_time_ = true;
  steps_since_reset_ = 0;
  energy_count_ = 0;
  out_ = BalanceOutput{};
  out_.support_sign = gait_.support_sign();
  walk_now_ = {};
}

const BalanceOutput& BalanceStage::update(const BalanceInput& in, double* q_target,
                                          std::size_t q_size) noexcept {
  double dt = have_time_ ? in.time - last_time_ : 0.0;
  if (!(dt >= 0.0) || dt > 0.1) dt = 0.0;  // clock jump or first call: do not integrate
  last_time_ = in.time;
  have_time_ = true;

  const int l = gait_.support_sign();
  const double ym = l * in.com_y_in_support;
  const double ydm = l * in.com_ydot_in_support;
  const BalanceMode mode =
      steps_since_reset_ < static_cast<std::uint64_t>(config_.startup_open_loop_steps)
          ? BalanceMode::open_loop
          : config_.mode;
  // Learn only from steps the learning controller placed: the apex after an open-loop start-up
  // step says nothing about the model's foot placement.
  const bool learning = mode == BalanceMode::timing_step_learning;
  double f = 0.0;
  if (learning) {
    watch_disturbance(in.time, ym, ydm);
    // The apex is tracked over the whole step; the states are remembered from
    // record_from_phase on (0: the paper's every state of the step).
    learner_.record(ym, ydm, gait_.phase() >= config_.learner.record_from_phase);
    f = learner_.correction(ym, ydm);
  }
  const CaptureStepInput ci{in.com_y_in_support, in.com_ydot_in_support, l, gait_.time_in_step(),
                            f};
  out_.command = compute_capture_step(config_.controller, mode, ci);
  out_.mode_used = mode;
  out_.learned_correction = mode == BalanceMode::timing_step_learning ? f : 0.0;

  // Sagittal: nothing in the paper's lateral controllers balances pitch, and a robot stepping in
  // place drifts forward or backward until it falls. The swing foot lands on (a fraction of) the
  // sagittal capture point x + xdot / omega of the LIP, in every mode, so the four controllers
  // differ in their lateral control only.
  // A small pull back to the spot where stepping started keeps a biased CoM estimate from walking
  // the robot away.
  // Walking: the ramped velocity times this step's predicted duration gives the stride, the
  // turn and, on the leading leg, the extra width (stepping on the spot at v = 0). The start-up
  // steps stay on the spot.
  const bool launching =
      steps_since_reset_ < static_cast<std::uint64_t>(config_.startup_open_loop_steps);
  walk_now_ = ramp_toward(config_.walk, walk_now_, launching ? WalkVelocity{} : walk_target_, dt);
  const double step_time = gait_.time_in_step() + out_.command.T;
  const double stride = walk_now_.v_x * step_time, turn = walk_now_.omega_z * step_time;
  if (walk_now_.v_y * l > 0.0) {
    // The wider step stays within the reach the controller's step limits allow.
    const double wider = std::abs(out_.command.step_size) + 2.0 * std::abs(walk_now_.v_y) * step_time;
    out_.command.step_size = l * std::min(wider, config_.controller.max_step_size);
  }
  // The capture point's reference moves with the walk (x + xdot / omega is v_x / omega ahead of
  // the CoM), and so does the spot the pull-back aims at (the planned strides).
  // Sagittal: the model's pendulum; the identified C and p describe the lateral motion only.
  const double xi = in.com_x_in_support +
                    (in.com_xdot_in_support - walk_now_.v_x) / config_.controller.omega_gravity;
  const double x_from_spot =
      gait_.sagittal_odometry() - gait_.planned_stride_sum() + in.com_x_in_support;
  const double x_step = std::isfinite(xi) ? config_.gait.sagittal_gain * xi -
                                                config_.gait.sagittal_position_gain * x_from_spot
                                          : 0.0;
  GaitCommand gc{out_.command.T, out_.command.step_size, x_step, !launching};
  gc.stride = stride;
  gc.turn = turn;
  out_.exchanged = gait_.update(dt, gc, in.swing_sole_height);
  if (out_.exchanged) {
    ++steps_since_reset_;
    if (learning) learner_.support_exchanged();
    energy_count_ = 0;  // the energy is about the new support foot from here
  }
  out_.support_sign = gait_.support_sign();
  out_.phase = gait_.phase();
  out_.steps = steps_since_reset_;

  out_.ik_ok = true;
  for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
    LegAngles q{};
    out_.ik_ok &= ik_.solve(leg, gait_.foot(leg), q);
    const auto& idx = leg_joints_[static_cast<std::size_t>(leg)];
    for (std::size_t k = 0; k < 6; ++k) {
      const auto j = static_cast<std::size_t>(idx[k]);
      if (j < q_size) q_target[j] = q[k];
    }
  }
  return out_;
}

}  // namespace capstep::control
