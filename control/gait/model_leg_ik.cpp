#include "control/gait/model_leg_ik.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace capstep::control {

ModelLegIk::ModelLegIk(const RobotModel& model)
    : legs_{make_leg_ik_model(model, Foot::left), make_leg_ik_model(model, Foot::right)} {}

bool ModelLegIk::solve(GaitLeg leg, const FootTarget& t, LegAngles& q) const noexcept {
  Transform X_hip_sole;
  X_hip_sole.p = Eigen::Vector3d(t.p_hip_sole[0], t.p_hip_sole[1], t.p_hip_sole[2]);
  if (t.roll != 0.0 || t.pitch != 0.0 || t.yaw != 0.0) {
    X_hip_sole.R = (Eigen::AngleAxisd(t.yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(t.pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(t.roll, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  }
  const LegIkResult r = leg_ik(legs_[static_cast<std::size_t>(leg)], X_hip_sole, q);
  return !r.clamped();
}

double ModelLegIk::hip_width() const noexcept {
  return std::abs(legs_[0].hip_in_trunk.y() - legs_[1].hip_in_trunk.y());
}

std::array<std::array<int, 6>, 2> ModelLegIk::leg_joints() const noexcept {
  return {legs_[0].q_index, legs_[1].q_index};
}

}  // namespace capstep::control
