#pragma once
/// A Dynamixel MX(2.0) servo in position mode (operating mode 3), as a physical torque law.
///
/// Firmware (e-manual, control table 80/82/84): with the position error e in encoder ticks
/// (4096 per turn), the PID output in PWM units (885 = 100 % duty) is
///   u = KpP * e + KpI * sum(e) + KpD * (e_k - e_k-1),  KpP = P/128, KpI = I/65536, KpD = D/16,
/// clamped to the PWM limit (addr 36). Assumption (not in the manual): the firmware loop runs at
/// 1 kHz, so sum and difference are taken per millisecond, whatever the physics step.
/// Motor: a DC motor behind the gearbox at duty d = u/885 and supply voltage V has the linear
/// torque-speed line through stall torque and no-load speed:
///   tau = tau_stall * d * V/V_nom - b * omega,   b = tau_stall / omega_no_load (back-EMF),
/// limited to +-min(tau_stall, k_t * I_limit) with k_t = tau_stall / I_stall, and driven no faster
/// than the velocity limit (addr 44). Written as a velocity motor: tau = b * (v_star - omega) with
/// v_star = omega_no_load * d * V/V_nom, which ODE can solve implicitly (World::set_motor).
/// Current i = tau / k_t; winding resistance R = V_nom / I_stall; temperature is first order:
///   C dT/dt = i^2 R - (T - T_amb)/R_th,  C = tau_th / R_th.
/// Above the temperature limit the servo sets the overheating bit (addr 70 bit 2) and drops
/// torque, as its default Shutdown (addr 63 = 0x34) does, until reset.
/// Optional gear play: the error inside +-backlash/2 produces no drive (a dead band).
/// Implicit stiffness (for the implicit motor): while the PWM is not saturated, the P term is
/// evaluated at the end of the step, K*e(q + h*omega) = K*e(q) - K*h*omega, which moves K*h into
/// the damping: tau = (b + K h) * (v_star' - omega), v_star' = tau_stall*d*V/V_nom / (b + K h).
/// Same continuous law, but stable for stiff gains on light links at 1 ms.
#include "control/actuation/servo_compliance.hpp"
#include "sim/robot_description.hpp"
#include "sim/sim_config.hpp"

#include <cstdint>

namespace capstep::sim {

inline constexpr double kTicksPerRev = 4096.0;
inline constexpr double kPwmFull = control::kDxlPwmFull;  // 100 % duty (addr 36)
inline constexpr std::uint8_t kErrorInputVoltage = 1U << 0U;
inline constexpr std::uint8_t kErrorOverheating = 1U << 2U;

/// Servo constants resolved at configure time.
struct ServoParams {
  double kp_pwm_per_tick = 850.0 / 128.0;
  double ki_pwm_per_tick_ms = 0.0;
  double kd_pwm_per_tick = 0.0;  ///< per tick of error change per millisecond
  double pwm_limit = kPwmFull;
  double stall_torque_nm = 8.4;
  double no_load_speed_rad_s = 4.71;
  double damping_nm_s_rad = 8.4 / 4.71;  ///< b = stall torque / no-load speed
  double torque_limit_nm = 8.4;
  double torque_constant_nm_a = 8.4 / 5.2;
  double winding_resistance_ohm = 12.0 / 5.2;
  double nominal_voltage_v = 12.0;
  double velocity_limit_rad_s = 4.71;
  double backlash_rad = 0.0;
  double ambient_c = 25.0;
  double thermal_resistance_k_w = 4.0;
  double thermal_capacity_j_k = 75.0;
  double temperature_limit_c = 80.0;
};

/// Per-servo mutable state.
struct ServoState {
  double integral_ticks_ms = 0.0;
  double last_error_ticks = 0.0;
  bool has_last_error = false;
  double temperature_c = 25.0;
  double torque_nm = 0.0;  ///< last applied output torque
  double current_a = 0.0;
  double pwm = 0.0;  ///< last duty in PWM units
  std::uint8_t error_bits = 0;
  bool torque_off = false;  ///< shut down by an error
};

/// The drive for one physics step: torque = clamp(b * (v_star - omega), +-torque_max).
struct ServoDrive {
  double v_star_rad_s = 0.0;
  double torque_max_nm = 0.0;  ///< 0 = limp (torque disabled)
  double damping_nm_s_rad = 0.0;
};

ServoParams make_servo_params(const ServoSpec& spec, const ServoConfig& cfg,
                              const PidGainsTicks& gains);
ServoState initial_servo_state(const ServoParams& p) noexcept;

/// Angle in ticks of the output encoder (centre 2048 = 0 rad), rounded as the servo reports it.
std::int32_t angle_to_ticks(double q_rad) noexcept;
double ticks_to_angle(std::int32_t ticks) noexcept;

/// One firmware update over `dt_s`: PID on the quantised encoder angle, duty, velocity target.
/// `stiffness` scales P in [0, 1]; `enabled` false makes the servo limp. Loop function.
ServoDrive servo_drive(const ServoParams& p, ServoState& s, double q_goal_rad,
                       double q_measured_rad, double stiffness, bool enabled,
                       double supply_voltage_v, double dt_s, bool implicit_stiffness) noexcept;

/// Position stiffness of the unsaturated servo, dtau/dq (N*m/rad), at full stiffness.
double servo_stiffness_nm_rad(const ServoParams& p, double supply_voltage_v) noexcept;

/// Torque the drive applies at output speed `omega` (the explicit law, also used to report it).
double servo_torque(const ServoDrive& d, double omega_rad_s) noexcept;

/// After the step: records torque, current and heat; sets error bits and shuts down when hot.
void servo_after_step(const ServoParams& p, ServoState& s, double torque_nm,
                      double supply_voltage_v, double dt_s) noexcept;

}  // namespace capstep::sim
