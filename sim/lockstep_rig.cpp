#include "sim/lockstep_rig.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/actuation_check.hpp"
#include "sim/model_adapter.hpp"

namespace capstep::sim {

SupportSoleTruth::SupportSoleTruth(const control::RobotModel& model, const Simulation& sim) {
  for (const control::Foot foot_id : {control::Foot::left, control::Foot::right}) {
    const auto k = static_cast<std::size_t>(foot_id);
    const control::Link& sole = model.link(static_cast<std::size_t>(model.sole_link(foot_id)));
    const control::Link& foot = model.link(static_cast<std::size_t>(sole.parent));
    const control::Transform& X =
        model.joint(static_cast<std::size_t>(sole.parent_joint)).X_parent_child_zero;
    X_foot_sole_[k].linear() = X.R;
    X_foot_sole_[k].translation() = X.p;
    const int body = sim.world().robot().find_body(foot.name);
    if (body < 0)
      throw std::runtime_error("ground truth: no simulated body for the foot link '" + foot.name +
                               "'");
    foot_body_[k] = static_cast<std::size_t>(body);
  }
}

LateralState SupportSoleTruth::operator()(const Simulation& sim, int support_sign) const noexcept {
  const auto k =
      static_cast<std::size_t>(support_sign > 0 ? control::Foot::right : control::Foot::left);
  const World& world = sim.world();
  const Eigen::Isometry3d X_world_sole = world.link_pose(foot_body_[k]) * X_foot_sole_[k];
  const Eigen::Vector3d x = X_world_sole.linear().col(0);
  const double psi = std::atan2(x.y(), x.x());
  const Eigen::Vector2d lateral(-std::sin(psi),
                                std::cos(psi));  // support frame y in the world
  const Eigen::Vector3d c = world.com() - X_world_sole.translation();
  const Eigen::Vector3d v = world.com_velocity();
  return {lateral.dot(c.head<2>()), lateral.dot(v.head<2>())};
}

LockstepRig::LockstepRig(const control::RobotModel& model, const control::BalanceConfig& balance,
                         const SimConfig& sim_config, std::uint64_t seed)
    : LockstepRig(model, balance, control::neutral_actuation_config(model), sim_config, seed) {}

LockstepRig::LockstepRig(const control::RobotModel& model, const control::BalanceConfig& balance,
                         const control::ActuationConfig& actuation, const SimConfig& sim_config,
                         std::uint64_t seed)
    : description_(describe_robot(model)),
      simulation_(description_, sim_config),
      hardware_(simulation_, {Pacing::lockstep, 1.0 / model.config().servo_rate_hz}),
      cycle_(model, balance, actuation),
      truth_(model, simulation_) {
  check_actuation_gains(model, actuation, simulation_);
  simulation_.reset(seed);
  hardware_.configure();
  hardware_.activate();
}

const control::CycleRecord& LockstepRig::sense() noexcept {
  hardware_.read(frame_, 0);
  return cycle_.update(frame_, command_);
}

bool LockstepRig::run_for(double duration_s) noexcept {
  const long n = periods(duration_s);
  for (long i = 0; i < n; ++i) {
    step();
    if (fell()) return false;
  }
  return true;
}

void LockstepRig::reset_after_fall() noexcept {
  simulation_.reset_to_standing();
  cycle_.reset();
}

void LockstepRig::reset(std::uint64_t seed) noexcept {
  simulation_.reset(seed);
  cycle_.reset();
}

}  // namespace capstep::sim
