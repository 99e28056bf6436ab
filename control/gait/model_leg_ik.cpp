#include "control/gait/model_leg_ik.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace capstep::control {

ModelLegIk::ModelLegIk(const RobotModel& model)
    : chains_{make_leg_chain(model, Foot::left), make_leg_chain(model, Foot::right)} {
  try {
    analytic_ = {make_leg_ik_model(model, Foot::left), make_leg_ik_model(model, Foot::right)};
    solver_ = LegIkSolver::analytic;
  } catch (const std::runtime_error& e) {
    solver_ = LegIkSolver::numeric;
    refusal_ = e.what();
  }
  for (std::size_t l = 0; l < 2; ++l) {
    for (std::size_t k = 0; k < 6; ++k) {
      warm_[l][k] = model.standing_pose()[static_cast<std::size_t>(chains_[l].q_index[k])];
    }
  }
}

bool ModelLegIk::solve(GaitLeg leg, const FootTarget& t, LegAngles& q) const noexcept {
  Transform X_hip_sole;
  X_hip_sole.p = Eigen::Vector3d(t.p_hip_sole[0], t.p_hip_sole[1], t.p_hip_sole[2]);
  if (t.roll != 0.0 || t.pitch != 0.0 || t.yaw != 0.0) {
    X_hip_sole.R = (Eigen::AngleAxisd(t.yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(t.pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(t.roll, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  }
  const auto i = static_cast<std::size_t>(leg);
  if (solver_ == LegIkSolver::analytic) {
    last_[i] = leg_ik(analytic_[i], X_hip_sole, q);
    return !last_[i].clamped();
  }
  q = warm_[i];
  last_[i] = leg_ik_numeric(chains_[i], params_, X_hip_sole, q);
  warm_[i] = q;
  return !last_[i].clamped();
}

double ModelLegIk::hip_width() const noexcept {
  return std::abs(chains_[0].hip_in_trunk.y() - chains_[1].hip_in_trunk.y());
}

std::array<std::array<int, 6>, 2> ModelLegIk::leg_joints() const noexcept {
  return {chains_[0].q_index, chains_[1].q_index};
}

}  // namespace capstep::control
