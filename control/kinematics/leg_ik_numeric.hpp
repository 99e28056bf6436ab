#pragma once
/// Numerical inverse kinematics of any 6-DOF leg (leg_chain.hpp): sole pose in the hip frame ->
/// six leg angles, by damped least squares (Wampler 1986, Nakamura & Hanafusa 1986; Buss,
/// "Introduction to Inverse Kinematics with Jacobian Transpose, Pseudoinverse and Damped Least
/// Squares methods", 2004, section 5) with Levenberg-Marquardt's damping schedule:
///   e   = [ p_target - p(q) ;  s log(R_target R(q)^T) ]        (hip frame; s = kRotationScale_m)
///   dq  = (J_s^T J_s + lambda^2 I)^-1 J_s^T e,   J_s = diag(1, 1, 1, s, s, s) J
///   q'  = clamp(q + clamp(dq, +-kMaxStep_rad), lower, upper)
///   |e(q')| < |e(q)|: q <- q', lambda <- lambda / 10;  else lambda <- 10 lambda (q kept)
/// for at most `max_iterations` iterations (one Jacobian each), stopping when |e_p| < tol_m and
/// |e_R| < tol_rad. Near a solution lambda falls below the smallest singular value of J_s and the
/// update is Newton's (quadratic convergence); at a singularity (straight knee) or against the
/// limits the damping grows and bounds the step. Warm-started from `q` (the last cycle's answer):
/// in the loop a new target is within millimetres of the last, and 2-4 iterations reach 1e-12 m.
/// Loop function: noexcept, allocation-free (fixed-size Eigen), bounded iteration.
#include <array>

#include "control/kinematics/leg_chain.hpp"
#include "control/kinematics/leg_ik.hpp"

namespace capstep::control {

struct LegIkNumericParams {
  int max_iterations = 40;  ///< the bound on the work per call
  double tol_m = 1e-12;     ///< stop when the sole is this close ...
  double tol_rad = 1e-12;   ///< ... and this well aligned
  double damping = 1e-3;    ///< initial lambda, on the scaled Jacobian (m/rad)
  double min_damping = 1e-9;
  double max_damping = 1.0;
};

/// Rotation errors are scaled by this length to weigh them against position errors [m].
inline constexpr double kRotationScale_m = 0.1;
/// Largest change of one angle per iteration [rad] (far from the answer, a trust region).
inline constexpr double kMaxStep_rad = 0.3;

/// Solves for the six angles placing the sole at X_hip_sole, starting from `q` (in: warm start,
/// out: the answer). Angles stay within the chain's limits. Not reached within the iterations
/// (out of reach, or limits in the way): `reach_clamped` with `reach_error_m` the remaining
/// position error, `q` the best pose found; joints ending on a limit in that case are flagged in
/// `clamped_joints`. `iterations` says how many were used.
LegIkResult leg_ik_numeric(const LegChain& leg, const LegIkNumericParams& params,
                           const Transform& X_hip_sole, std::array<double, 6>& q) noexcept;

}  // namespace capstep::control
