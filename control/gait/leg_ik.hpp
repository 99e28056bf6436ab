#pragma once
/// The leg inverse kinematics the gait drives: a foot pose in its hip frame -> six leg joint
/// angles in the model's leg order (hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll).
/// ModelLegIk (model_leg_ik.hpp) implements this on the robot model (analytic or numerical);
/// SimpleLegIk (simple_leg_ik.hpp) is a geometry-only stand-in for tests and benchmarks.
#include <array>
#include <cstdint>

namespace capstep::control {

/// Index of a leg in per-leg arrays; same order as the model's `Foot` (left = 0, right = 1).
enum class GaitLeg : std::uint8_t { left = 0, right = 1 };

/// Target pose of a sole frame in its hip frame (hip frame: origin at the hip axes' intersection,
/// axes parallel to the trunk: x forward, y left, z up). Orientation as roll-pitch-yaw (Z-Y-X) of
/// the sole relative to the hip frame [rad]; all zero = sole parallel to the trunk.
struct FootTarget {
  std::array<double, 3> p_hip_sole{0.0, 0.0, 0.0};  ///< [m]
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

/// Leg joint angles, model leg order.
using LegAngles = std::array<double, 6>;

class LegIk {
 public:
  virtual ~LegIk() = default;
  /// Solves for `leg`; false (q untouched or clamped to the nearest reachable pose, documented by
  /// the implementation) when the pose is out of reach. Loop function: noexcept, no allocation.
  virtual bool solve(GaitLeg leg, const FootTarget& target, LegAngles& q) const noexcept = 0;
};

}  // namespace capstep::control
