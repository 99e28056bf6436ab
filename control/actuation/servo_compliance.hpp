#pragma once
/// A P-controlled Dynamixel MX(2.0) servo in control terms: its position stiffness, its torque
/// limit, the goal position that makes it produce a feed-forward torque, and the goal current of
/// the current-based alternative. Written against the Protocol 2.0 control table
/// (ROBOTIS e-manual, MX-64(2.0)/MX-106(2.0) control table, addresses 36, 84, 102), not
/// against the simulator.
///
/// Stiffness. In position mode (Operating Mode 11 = 3) the firmware's P term gives the PWM output
/// u = KpP e with KpP = P/128 (Position P Gain, addr 84) and e the position error in encoder ticks
/// (ticks_per_rev = 4096 per turn), 885 PWM units = 100 % duty (PWM Limit, addr 36). A DC motor at
/// stall produces torque in proportion to its duty and supply voltage: tau = tau_stall u/885
/// V/V_nom (tau_stall at V_nom, the e-manual's figure at the configured supply voltage). With e =
/// (q_goal - q) ticks_per_rev / 2 pi:
///   tau = K_s (q_goal - q),
///   K_s [N m/rad] = (P/128) (ticks_per_rev / 2 pi) / 885 * tau_stall * servo_count * V/V_nom,
/// servos of one joint acting in parallel, saturating at |tau| <= servo_count tau_stall (the duty
/// cannot exceed 100 %). At zero speed; the back-EMF damping and the I and D terms (0 as shipped)
/// are left out. At P = 850 an MX-106 at 12 V gives K_s = 41 N m/rad, at P = 6000 290 N m/rad.
///
/// Compliance. ActuatorCommand::stiffness s in [0, 1] scales the P gain: the driver writes
/// round(s P) (drivers/dxl/bus_master.cpp), so the servo's stiffness is K_s(round(s P)).
/// Feed-forward by substitution (Schwarz and Behnke, RoboCup 2013 Symposium): to produce
/// tau_ff while tracking q_ref, send
///   q_goal = q_ref + tau_ff / K_s(round(s P)).
/// The offset is clamped to what the servo can produce, |tau_ff| <= servo_count tau_stall: a
/// larger offset adds no torque while the load holds (the duty is saturated) but leaves a goal far
/// from q_ref that the joint would slam towards once the load goes. A stiffness whose rounded P
/// gain is below `limp_below` of the nominal one is treated as limp: no substitution (the division
/// would blow up), q_goal = q_ref.
///
/// Current-based alternative (Operating Mode 5, current-based position): the position loop's output
/// is limited by Goal Current (addr 102), so the goal current is the torque budget. Per servo:
///   I_goal = (|tau_ff| + margin) / (servo_count k_t),  k_t = tau_stall / I_stall,
/// limited to the stall current (more current gives no more torque).
///
/// All functions are noexcept and allocation-free (loop-safe) except make_servo_joint_params
/// (configure time).
#include <cstdint>

#include "control/model/robot_model.hpp"

namespace capstep::control {

/// PWM units of 100 % duty (PWM Limit, addr 36).
inline constexpr double kDxlPwmFull = 885.0;
/// Position P Gain units: KpP = P / kDxlPositionPGainDivisor (addr 84).
inline constexpr double kDxlPositionPGainDivisor = 128.0;

/// Servo constants of one joint, resolved at configure time.
struct ServoJointParams {
  double nominal_p_gain = 850.0;      ///< Position P Gain (addr 84) at stiffness 1
  double ticks_per_rev = 4096.0;      ///< encoder ticks per output turn
  double stall_torque_nm = 8.4;       ///< one servo, at the configured supply voltage
  std::uint32_t servo_count = 1;      ///< servos in parallel on the joint
  double stall_current_a = 5.2;       ///< one servo, at the configured supply voltage
  double stiffness_nm_rad = 0.0;      ///< K_s at stiffness 1, V = V_nom (all servos)
  double torque_limit_nm = 0.0;       ///< servo_count * stall torque
  double torque_constant_nm_a = 0.0;  ///< k_t of one servo, stall torque / stall current
};

/// K_s (N m/rad) of `servo_count` servos in parallel at Position P Gain `p_gain` (control-table
/// units), encoder resolution `ticks_per_rev`, stall torque `stall_torque_nm` of one servo at
/// V_nom, and supply ratio V/V_nom. Loop-safe.
double servo_position_stiffness_nm_rad(double p_gain, double ticks_per_rev, double stall_torque_nm,
                                       std::uint32_t servo_count,
                                       double voltage_ratio = 1.0) noexcept;

/// Resolves a joint's servo constants from its ServoSpec (stall torque at the configured supply),
/// the nominal P gain the drivers use at stiffness 1, and one servo's stall current (A).
/// Configure time.
ServoJointParams make_servo_joint_params(const ServoSpec& spec, double nominal_p_gain,
                                         double stall_current_a) noexcept;

/// The stiffness scale the servo ends up with: round(s P) / P, with s clamped to [0, 1] (the
/// driver writes an integer gain). Loop-safe.
double effective_stiffness(const ServoJointParams& p, double stiffness) noexcept;

/// Torque (N m) the servo produces at stiffness s for goal and measured angles (rad), static and
/// saturated: clamp(K_s(round(s P)) (q_goal - q), +-torque_limit). Loop-safe.
double servo_torque_nm(const ServoJointParams& p, double stiffness, double q_goal_rad,
                       double q_rad) noexcept;

/// Goal position (rad) by substitution: q_ref + clamp(tau_ff, +-torque_limit) / K_s(round(s P));
/// q_ref when the effective stiffness is below `limp_below` (limp). Loop-safe.
double substituted_goal_rad(const ServoJointParams& p, double q_ref_rad, double tau_ff_nm,
                            double stiffness, double limp_below) noexcept;

/// Goal current (A, per servo, >= 0) for a torque budget |tau_ff| + margin_nm, limited to the stall
/// current. Loop-safe.
double goal_current_a(const ServoJointParams& p, double tau_ff_nm, double margin_nm) noexcept;

}  // namespace capstep::control
