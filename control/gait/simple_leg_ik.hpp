#pragma once
/// Closed-form IK of an idealised 6-DOF leg: hip yaw (z), hip roll (x), hip pitch (y) intersecting
/// at the hip origin; thigh and shank of lengths l_thigh, l_shank along -z at zero angles; ankle
/// pitch (y) and roll (x) intersecting at the ankle; the sole `sole_height` below the ankle. Joint
/// signs follow the right-hand rule about the hip-frame axes (knee flexion is positive).
/// It handles yaw and a flat sole only: it ignores the target's roll and pitch, so it cannot follow
/// the stepping gait's trunk lean (gait.trunk_lean != 0). The robot model's IK (with the URDF's
/// real offsets and any sole orientation) replaces it on the robot; this one serves tests and
/// benchmarks and documents the interface.
#include "control/gait/leg_ik.hpp"

namespace capstep::control {

class SimpleLegIk final : public LegIk {
 public:
  SimpleLegIk(double l_thigh, double l_shank, double sole_height) noexcept
      : l1_(l_thigh), l2_(l_shank), sole_(sole_height) {}

  /// Out of reach (hip-ankle distance > l1 + l2 or < |l1 - l2|): the leg is solved for the
  /// nearest reachable distance along the same direction and false is returned.
  bool solve(GaitLeg leg, const FootTarget& target, LegAngles& q) const noexcept override;

  /// Forward kinematics of the same leg (sole position in the hip frame) for tests.
  std::array<double, 3> sole_position(const LegAngles& q) const noexcept;

 private:
  double l1_, l2_, sole_;
};

}  // namespace capstep::control
