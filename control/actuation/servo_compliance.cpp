// The P-controlled MX(2.0) servo in control terms. The formulas and their sources are at the top of
// servo_compliance.hpp.
#include "control/actuation/servo_compliance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace capstep::control {

double servo_position_stiffness_nm_rad(double p_gain, double ticks_per_rev, double stall_torque_nm,
                                       std::uint32_t servo_count, double voltage_ratio) noexcept {
  const double kp_pwm_per_tick = p_gain / kDxlPositionPGainDivisor;
  const double ticks_per_rad = ticks_per_rev / (2.0 * std::numbers::pi);
  return kp_pwm_per_tick * ticks_per_rad / kDxlPwmFull * stall_torque_nm *
         static_cast<double>(servo_count) * voltage_ratio;
}

ServoJointParams make_servo_joint_params(const ServoSpec& spec, double nominal_p_gain,
                                         double stall_current_a) noexcept {
  ServoJointParams p;
  p.nominal_p_gain = nominal_p_gain;
  p.ticks_per_rev = spec.ticks_per_rev;
  p.stall_torque_nm = spec.stall_torque_nm;
  p.servo_count = spec.count;
  p.stall_current_a = stall_current_a;
  p.stiffness_nm_rad = servo_position_stiffness_nm_rad(nominal_p_gain, spec.ticks_per_rev,
                                                       spec.stall_torque_nm, spec.count);
  p.torque_limit_nm = static_cast<double>(spec.count) * spec.stall_torque_nm;
  p.torque_constant_nm_a = stall_current_a > 0.0 ? spec.stall_torque_nm / stall_current_a : 0.0;
  return p;
}

double effective_stiffness(const ServoJointParams& p, double stiffness) noexcept {
  if (!(p.nominal_p_gain > 0.0)) return 0.0;
  const double s = std::clamp(stiffness, 0.0, 1.0);
  return std::round(s * p.nominal_p_gain) / p.nominal_p_gain;  // as the driver's lround
}

double servo_torque_nm(const ServoJointParams& p, double stiffness, double q_goal_rad,
                       double q_rad) noexcept {
  const double k = effective_stiffness(p, stiffness) * p.stiffness_nm_rad;
  return std::clamp(k * (q_goal_rad - q_rad), -p.torque_limit_nm, p.torque_limit_nm);
}

double substituted_goal_rad(const ServoJointParams& p, double q_ref_rad, double tau_ff_nm,
                            double stiffness, double limp_below) noexcept {
  const double s = effective_stiffness(p, stiffness);
  if (s < limp_below || !(s > 0.0) || !(p.stiffness_nm_rad > 0.0)) return q_ref_rad;
  const double tau = std::clamp(tau_ff_nm, -p.torque_limit_nm, p.torque_limit_nm);
  return q_ref_rad + tau / (s * p.stiffness_nm_rad);
}

double goal_current_a(const ServoJointParams& p, double tau_ff_nm, double margin_nm) noexcept {
  if (!(p.torque_constant_nm_a > 0.0)) return 0.0;
  const double budget_nm = std::abs(tau_ff_nm) + std::max(margin_nm, 0.0);
  const double per_servo_a =
      budget_nm / (static_cast<double>(p.servo_count) * p.torque_constant_nm_a);
  return std::min(per_servo_a, p.stall_current_a);
}

}  // namespace capstep::control
