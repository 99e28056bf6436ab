#include "control/kinematics/leg_ik_numeric.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace capstep::control {
namespace {

// log(R) as a rotation vector (angle * axis).
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) noexcept {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

namespace {

// Sole pose, Jacobian (rotation rows scaled) and the scaled error at q.
struct Eval {
  Transform X;
  Eigen::Matrix<double, 6, 6> J;
  Eigen::Matrix<double, 6, 1> e;
  double err_p = 0.0, err_r = 0.0, cost = 0.0;
};

void evaluate(const LegChain& leg, const Transform& target, const std::array<double, 6>& q,
              Eval& ev) noexcept {
  leg_jacobian(leg, q, ev.X, ev.J);
  ev.J.bottomRows<3>() *= kRotationScale_m;
  ev.e.head<3>() = target.p - ev.X.p;
  const Eigen::Vector3d r = rotation_vector(target.R * ev.X.R.transpose());
  ev.e.tail<3>() = kRotationScale_m * r;
  ev.err_p = ev.e.head<3>().norm();
  ev.err_r = r.norm();
  ev.cost = ev.e.squaredNorm();
}

}  // namespace

LegIkResult leg_ik_numeric(const LegChain& leg, const LegIkNumericParams& params,
                           const Transform& X_hip_sole, std::array<double, 6>& q) noexcept {
  LegIkResult res;
  for (std::size_t k = 0; k < 6; ++k) {
    if (!std::isfinite(q[k])) q[k] = 0.0;
    q[k] = std::clamp(q[k], leg.lower_rad[k], leg.upper_rad[k]);
  }
  // Levenberg-Marquardt's damping schedule: a step that lowers the error is taken and the damping
  // divided by 10 (towards Newton's step); one that does not is refused and the damping
  // multiplied by 10 (towards a short gradient step). Each iteration costs one Jacobian.
  Eval cur, trial;
  evaluate(leg, X_hip_sole, q, cur);
  double lambda = params.damping;
  int it = 0;
  for (; it < params.max_iterations; ++it) {
    if (cur.err_p < params.tol_m && cur.err_r < params.tol_rad) break;
    Eigen::Matrix<double, 6, 6> A = cur.J.transpose() * cur.J;
    A.diagonal().array() += lambda * lambda;
    const Eigen::Matrix<double, 6, 1> dq = A.llt().solve(cur.J.transpose() * cur.e);
    std::array<double, 6> q_new = q;
    for (std::size_t k = 0; k < 6; ++k) {
      const double step = std::clamp(dq[static_cast<Eigen::Index>(k)], -kMaxStep_rad, kMaxStep_rad);
      q_new[k] = std::clamp(q[k] + step, leg.lower_rad[k], leg.upper_rad[k]);
    }
    evaluate(leg, X_hip_sole, q_new, trial);
    if (trial.cost < cur.cost) {
      q = q_new;
      std::swap(cur, trial);
      lambda = std::max(lambda * 0.1, params.min_damping);
    } else {
      lambda = std::min(lambda * 10.0, params.max_damping);
    }
  }
  res.iterations = static_cast<std::uint8_t>(std::min(it, 255));
  // Converged to the tolerance the tests ask of FK(IK) (1e-9 m): anything left is not reachable.
  constexpr double kReached_m = 1e-9, kReached_rad = 1e-9;
  if (!(cur.err_p < kReached_m && cur.err_r < kReached_rad)) {
    res.reach_clamped = true;
    res.reach_error_m = cur.err_p;
    for (std::size_t k = 0; k < 6; ++k) {
      if (q[k] <= leg.lower_rad[k] || q[k] >= leg.upper_rad[k]) {
        res.limits_clamped = true;
        res.clamped_joints = static_cast<std::uint8_t>(res.clamped_joints | (1u << k));
      }
    }
  }
  return res;
}

}  // namespace capstep::control
