#include "control/motion/pose_ramp.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

void PoseRamp::plan(const Pose& q_from, const Pose& q_to, std::size_t dof,
                    const PoseRampLimits& limits) noexcept {
  from_ = q_from;
  to_ = q_to;
  dof_ = std::min(dof, kMaxJoints);
  double distance = 0.0;
  for (std::size_t j = 0; j < dof_; ++j) distance = std::max(distance, std::abs(to_[j] - from_[j]));
  profile_ = plan_fastest(distance, limits.max_velocity_rad_s, limits.max_acceleration_rad_s2);
  duration_s_ = profile_.duration_s;
}

void PoseRamp::sample(double t_s, Pose& q) const noexcept {
  const double u = profile_.distance > 0.0 ? profile_.path(t_s) / profile_.distance : 1.0;
  for (std::size_t j = 0; j < dof_; ++j) q[j] = from_[j] + (to_[j] - from_[j]) * u;
}

}  // namespace capstep::control
