#pragma once
/// Lateral linear inverted pendulum (LIP) in closed form.
///
/// Maths (capture-steps reference notes section 2; Missura & Behnke, "Lateral Capture Steps"):
///   ydd = omega^2 (y - z),   omega = sqrt(g / h)
///   y(t)  = y0 cosh(omega t) + (yd0 / omega) sinh(omega t)          (y relative to the pivot z)
///   yd(t) = omega y0 sinh(omega t) + yd0 cosh(omega t)
///   y(t)  = c1/2 e^{omega t} + c2/2 e^{-omega t},  c1 = y0 + yd0/omega,  c2 = y0 - yd0/omega
///   E     = yd^2/2 - omega^2 y^2 / 2   (orbital energy per unit mass, constant on a trajectory)
/// All positions are relative to the pivot (point foot, zero ZMP offset) in metres, velocities in
/// m/s, times in s. Every function here is pure, noexcept and allocation-free: safe in the loop.
#include "control/physical_constants.hpp"
#include <cmath>
#include <limits>

namespace capstep::control {

/// Lateral CoM state relative to the pivot: position y [m] and velocity ydot [m/s].
struct LipState {
  double y = 0.0;
  double ydot = 0.0;
};


/// omega = sqrt(g / h) [1/s] for a CoM height h [m] above the pivot; NaN unless h > 0 and g > 0.
double lip_omega(double com_height, double gravity = kStandardGravity) noexcept;

/// The state after time t [s] (t may be negative: the state t seconds ago).
LipState lip_propagate(const LipState& s, double omega, double t) noexcept;

/// Orbital energy per unit mass E = ydot^2/2 - omega^2 y^2/2 [m^2/s^2]. E < 0: the CoM turns at
/// an apex before reaching the pivot; E > 0: it crosses the pivot (or came from the other side).
double lip_orbital_energy(const LipState& s, double omega) noexcept;

/// Energy of the orbit whose apex (ydot = 0) lies at distance apex from the pivot: -omega^2 a^2/2.
double lip_energy_of_apex(double apex, double omega) noexcept;

/// Time [s] at which the CoM is at location x: the LATER of the (at most two) crossings of x on
/// the trajectory through s. It is negative when that crossing lies in the past. NaN when the
/// trajectory never passes x (no real root), e.g. x beyond an apex the CoM turns back from.
/// (Missura's Limp::tLoc; capture-steps notes section 2.)
double lip_time_to_location(const LipState& s, double omega, double x) noexcept;

/// Time [s] to the apex (ydot = 0): ln(c2/c1) / (2 omega); negative if the apex is past; NaN if
/// the trajectory has no apex (E >= 0 and not exactly at rest).
double lip_time_to_apex(const LipState& s, double omega) noexcept;

/// Time [s] at which the velocity equals v: the later root (Limp::tVel); NaN if never.
double lip_time_to_velocity(const LipState& s, double omega, double v) noexcept;

/// Signed apex location sqrt(-2E)/omega * sign(c1 + c2) for E < 0; NaN when there is no apex.
double lip_apex_location(const LipState& s, double omega) noexcept;

/// Pivot placement ("origin", Limp::origin): the location p, in the frame of s, of a new pivot
/// such that the CoM, continuing from s about p, passes through the state (x, v) relative to p.
/// From energy conservation about p: (y - p)^2 = (ydot^2 - v^2)/omega^2 + x^2, where the CoM
/// stays on the side of p given by sign(x). NaN when no such pivot exists.
/// The capture step primitive: lip_origin(s', omega, -alpha, 0) puts the next apex at alpha.
double lip_origin(const LipState& s, double omega, double x, double v) noexcept;

/// The constant ZMP (pivot) offset z, in the frame of s, that brings the CoM from s to location x
/// at time t > 0 (Missura's Limp::z; capture-steps notes 5.1): from y(t) - z = (y0 - z) cosh wt +
/// (yd0 / w) sinh wt, z = ((a + b) y0 + (a - b) yd0 / w - 2 x) / (a + b - 2), a = e^{wt},
/// b = e^{-wt}. NaN unless t > 0 and omega > 0 (and where e^{wt} overflows). Ill-conditioned
/// as t -> 0 (the denominator goes as (wt)^2): callers bound t from below and z to the foot.
double lip_zmp_to_reach(const LipState& s, double omega, double x, double t) noexcept;
}  // namespace capstep::control
