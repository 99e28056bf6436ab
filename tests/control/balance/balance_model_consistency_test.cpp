// config/balance.yaml against models/teensize.urdf: omega = sqrt(g/h) with h the CoM height above
// the sole in the standing (stepping) pose, computed by the model's kinematics.
#include <gtest/gtest.h>

#include <cmath>

#include "control/balance/balance_config.hpp"
#include "control/balance/lip.hpp"
#include "control/kinematics/forward_kinematics.hpp"
#include "control/model/robot_model.hpp"
#include "control/model/robot_state.hpp"

namespace capstep::control {
namespace {

TEST(BalanceModelConsistency, OmegaMatchesTheModelsComHeight) {
  const RobotModel model =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  const BalanceConfig c =
      load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  KinematicsData kin(model);
  forward_kinematics(model, kin, standing_pose(model));
  const Eigen::Vector3d& com = center_of_mass(model, kin);
  const Transform& sole = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(Foot::left))];
  const double h = com.z() - sole.p.z();
  EXPECT_NEAR(c.controller.omega_gravity, lip_omega(h, 9.81), 0.01 * c.controller.omega_gravity) << "h = " << h;
}

}  // namespace
}  // namespace capstep::control
