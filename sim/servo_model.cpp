#include "sim/servo_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace capstep::sim {
namespace {
constexpr double kRadPerTick = 2.0 * std::numbers::pi / kTicksPerRev;
}

ServoParams make_servo_params(const ServoSpec& spec, const ServoConfig& cfg,
                              const PidGainsTicks& gains) {
  ServoParams p;
  p.kp_pwm_per_tick = gains.p / 128.0;
  p.ki_pwm_per_tick_ms = gains.i / 65536.0;
  p.kd_pwm_per_tick = gains.d / 16.0;
  p.pwm_limit = cfg.pwm_limit;
  p.stall_torque_nm = spec.stall_torque_nm;
  p.no_load_speed_rad_s = spec.no_load_speed_rad_s;
  p.damping_nm_s_rad = spec.stall_torque_nm / spec.no_load_speed_rad_s;
  p.torque_constant_nm_a = spec.stall_torque_nm / spec.stall_current_a;
  // Dynamixel current limit (addr 38) defaults sit above the stall current, so the stall
  // torque is the binding limit unless a lower one is configured.
  p.torque_limit_nm = spec.stall_torque_nm;
  p.winding_resistance_ohm = spec.supply_voltage_v / (spec.stall_current_a);
  p.nominal_voltage_v = spec.supply_voltage_v;
  p.velocity_limit_rad_s = cfg.velocity_limit_rad_s > 0.0
                               ? std::min(cfg.velocity_limit_rad_s, spec.no_load_speed_rad_s)
                               : spec.no_load_speed_rad_s;
  p.backlash_rad = cfg.backlash_rad;
  p.ambient_c = cfg.ambient_temperature_c;
  // Servos in parallel each heat by their own share of the current and cool through their own
  // case: the lumped joint has n times the heat capacity and 1/n of the thermal resistance, so
  // its temperature is each servo's (same time constant). Its current and winding resistance are
  // already the pair's (n I, R / n), so the heat is n I^2 R, the sum of the servos'.
  const double n = static_cast<double>(std::max(1, spec.parallel_count));
  p.thermal_resistance_k_w = cfg.thermal_resistance_k_w / n;
  p.thermal_capacity_j_k = n * cfg.thermal_time_constant_s / cfg.thermal_resistance_k_w;
  p.temperature_limit_c = cfg.temperature_limit_c;
  return p;
}

ServoState initial_servo_state(const ServoParams& p) noexcept {
  ServoState s;
  s.temperature_c = p.ambient_c;
  return s;
}

std::int32_t angle_to_ticks(double q_rad) noexcept {
  return static_cast<std::int32_t>(std::lround(q_rad / kRadPerTick)) + 2048;
}

double ticks_to_angle(std::int32_t ticks) noexcept { return (ticks - 2048) * kRadPerTick; }

ServoDrive servo_drive(const ServoParams& p, ServoState& s, double q_goal_rad,
                       double q_measured_rad, double stiffness, bool enabled,
                       double supply_voltage_v, double dt_s, bool implicit_stiffness) noexcept {
  ServoDrive d;
  if (!enabled || s.torque_off) {
    s.integral_ticks_ms = 0.0;
    s.has_last_error = false;
    s.pwm = 0.0;
    return d;  // limp: no torque, no damping (the motor windings are open)
  }
  // The goal is quantised like Goal Position (addr 116); the measurement arrives in ticks.
  double e =
      static_cast<double>(angle_to_ticks(q_goal_rad)) - q_measured_rad / kRadPerTick - 2048.0;
  const double play_ticks = 0.5 * p.backlash_rad / kRadPerTick;
  if (play_ticks > 0.0) e = std::copysign(std::max(0.0, std::abs(e) - play_ticks), e);
  const double dt_ms = dt_s * 1000.0;
  s.integral_ticks_ms += e * dt_ms;
  const double de_per_ms = s.has_last_error ? (e - s.last_error_ticks) / dt_ms : 0.0;
  s.last_error_ticks = e;
  s.has_last_error = true;
  const double kp = p.kp_pwm_per_tick * std::clamp(stiffness, 0.0, 1.0);
  // Anti-windup: the integral never asks for more than the PWM limit on its own.
  if (p.ki_pwm_per_tick_ms > 0.0) {
    const double i_max = p.pwm_limit / p.ki_pwm_per_tick_ms;
    s.integral_ticks_ms = std::clamp(s.integral_ticks_ms, -i_max, i_max);
  }
  const double u =
      kp * e + p.ki_pwm_per_tick_ms * s.integral_ticks_ms + p.kd_pwm_per_tick * de_per_ms;
  s.pwm = std::clamp(u, -p.pwm_limit, p.pwm_limit);
  const bool saturated = s.pwm != u;
  const double duty = s.pwm / kPwmFull;
  const double v_scale = supply_voltage_v / p.nominal_voltage_v;
  double b = p.damping_nm_s_rad;
  if (implicit_stiffness && !saturated) {
    b += p.stall_torque_nm * v_scale * kp / (kPwmFull * kRadPerTick) * dt_s;
  }
  d.v_star_rad_s = std::clamp(p.stall_torque_nm * duty * v_scale / b, -p.velocity_limit_rad_s,
                              p.velocity_limit_rad_s);
  d.torque_max_nm = p.torque_limit_nm * std::min(1.0, v_scale);
  d.damping_nm_s_rad = b;
  return d;
}

double servo_stiffness_nm_rad(const ServoParams& p, double supply_voltage_v) noexcept {
  return p.stall_torque_nm * supply_voltage_v / p.nominal_voltage_v * p.kp_pwm_per_tick /
         (kPwmFull * kRadPerTick);
}

double servo_torque(const ServoDrive& d, double omega_rad_s) noexcept {
  return std::clamp(d.damping_nm_s_rad * (d.v_star_rad_s - omega_rad_s), -d.torque_max_nm,
                    d.torque_max_nm);
}

void servo_after_step(const ServoParams& p, ServoState& s, double torque_nm,
                      double supply_voltage_v, double dt_s) noexcept {
  s.torque_nm = torque_nm;
  s.current_a = torque_nm / p.torque_constant_nm_a;
  const double heat_w = s.current_a * s.current_a * p.winding_resistance_ohm;
  const double cool_w = (s.temperature_c - p.ambient_c) / p.thermal_resistance_k_w;
  s.temperature_c += dt_s * (heat_w - cool_w) / p.thermal_capacity_j_k;
  if (s.temperature_c >= p.temperature_limit_c) {
    s.error_bits |= kErrorOverheating;
    s.torque_off = true;
  }
  // MX(2.0) default voltage limits (addr 32/34): 9.5 .. 16.0 V; flagged, not a shutdown cause.
  if (supply_voltage_v < 9.5 || supply_voltage_v > 16.0) {
    s.error_bits |= kErrorInputVoltage;
  } else {
    s.error_bits &= static_cast<std::uint8_t>(~kErrorInputVoltage);
  }
}

}  // namespace capstep::sim
