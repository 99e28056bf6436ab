#include "control/gait/simple_leg_ik.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

bool SimpleLegIk::solve(GaitLeg /*leg*/, const FootTarget& t, LegAngles& q) const noexcept {
  // Ankle position: the sole is flat (parallel to the trunk), so the ankle is straight above it.
  const double cy = std::cos(t.yaw), sy = std::sin(t.yaw);
  const double ax = t.p_hip_sole[0], ay = t.p_hip_sole[1], az = t.p_hip_sole[2] + sole_;
  // Undo hip yaw: express the ankle in the yawed hip frame.
  const double x = cy * ax + sy * ay;
  const double y = -sy * ax + cy * ay;
  const double z = az;
  // Hip roll puts the leg plane through the ankle; the ankle roll cancels it (flat sole).
  const double roll = std::atan2(y, -z);
  const double zp = -std::sqrt(y * y + z * z);  // ankle height in the rolled leg plane
  double d = std::sqrt(x * x + zp * zp);
  const double d_max = l1_ + l2_, d_min = std::abs(l1_ - l2_) + 1e-9;
  const bool reachable = d <= d_max && d >= d_min;
  d = std::clamp(d, d_min, d_max);
  const double c_knee = std::clamp((l1_ * l1_ + l2_ * l2_ - d * d) / (2 * l1_ * l2_), -1.0, 1.0);
  const double knee = M_PI - std::acos(c_knee);
  // Angle of the hip->ankle line from -z toward +x, and the thigh's offset from that line.
  const double gamma = std::atan2(x, -zp);
  const double c_beta = std::clamp((l1_ * l1_ + d * d - l2_ * l2_) / (2 * l1_ * d), -1.0, 1.0);
  const double beta = std::acos(c_beta);
  // Rotation about +y by theta moves -z toward -x, so a forward foot needs negative hip pitch;
  // flexing the knee (positive) swings the shank back, the thigh leans forward by beta.
  const double hip_pitch = -(gamma + beta);
  const double ankle_pitch = -(hip_pitch + knee);
  q = {t.yaw, roll, hip_pitch, knee, ankle_pitch, -roll};
  return reachable;
}

std::array<double, 3> SimpleLegIk::sole_position(const LegAngles& q) const noexcept {
  // In the rolled, yawed leg plane: thigh pitch a = hip_pitch, shank pitch a + knee.
  const double a1 = q[2], a2 = q[2] + q[3];
  const double xp = -(l1_ * std::sin(a1) + l2_ * std::sin(a2));
  const double zp = -(l1_ * std::cos(a1) + l2_ * std::cos(a2));
  // Roll about x: (0, 0, zp) -> (0, -sin(r) zp, cos(r) zp).
  const double r = q[1];
  const double x = xp, y = -std::sin(r) * zp, z = std::cos(r) * zp;
  const double cy = std::cos(q[0]), sy = std::sin(q[0]);
  return {cy * x - sy * y, sy * x + cy * y, z - sole_};
}

}  // namespace capstep::control
