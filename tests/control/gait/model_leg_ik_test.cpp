// The gait's foot targets through the robot model's analytic IK, checked with the model's forward
// kinematics; and config/balance.yaml's gait geometry checked against models/teensize.urdf.
#include "control/gait/model_leg_ik.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <utility>

#include "control/balance/balance_config.hpp"
#include "control/balance/balance_stage.hpp"
#include "control/kinematics/forward_kinematics.hpp"
#include "control/model/robot_state.hpp"
#include "tests/control/balance/allocation_probe.hpp"

namespace capstep::control {
namespace {

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kRobot = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";
const std::string kBalance = std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml";

TEST(ModelLegIk, GaitFeetLandWhereTheGaitPutsThem) {
  const RobotModel model = RobotModel::load(kUrdf, kRobot);
  const ModelLegIk ik(model);
  const BalanceConfig c = load_balance_config(kBalance);
  SteppingGait gait(c.gait);
  KinematicsData kin(model);
  JointVector q = standing_pose(model);
  int checked = 0;
  for (int i = 0; i < 1500; ++i) {
    gait.update(0.001, {0.43 - gait.time_in_step(), gait.support_sign() * 0.2}, std::nan(""));
    if (i % 37 != 0) continue;
    for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
      LegAngles a{};
      ASSERT_TRUE(ik.solve(leg, gait.foot(leg), a)) << i;
      for (int k = 0; k < 6; ++k)
        q[ik.leg(leg).q_index[static_cast<std::size_t>(k)]] = a[static_cast<std::size_t>(k)];
    }
    forward_kinematics(model, kin, q);
    for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
      const Foot foot = leg == GaitLeg::left ? Foot::left : Foot::right;
      const Transform& X = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(foot))];
      const auto& p = gait.foot(leg).p_hip_sole;
      const Eigen::Vector3d expected = ik.leg(leg).hip_in_trunk + Eigen::Vector3d(p[0], p[1], p[2]);
      EXPECT_LT((X.p - expected).norm(), 1e-9) << i;
      EXPECT_LT((X.R - Eigen::Matrix3d::Identity()).norm(), 1e-9) << "soles stay flat";
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

// The tilt compensation turns the swing sole against the trunk's tilt: roll and pitch must come
// out of the forward kinematics as asked (R_hip_sole = Rz(yaw) Ry(pitch) Rx(roll)).
TEST(ModelLegIk, TiltedSoleTargetsComeOutOfTheForwardKinematics) {
  const RobotModel model = RobotModel::load(kUrdf, kRobot);
  const ModelLegIk ik(model);
  KinematicsData kin(model);
  for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) {
    for (const auto& [roll, pitch] : {std::pair{0.2, 0.0}, {-0.2, 0.0}, {0.0, 0.15}, {0.1, -0.1}}) {
      FootTarget t;
      t.p_hip_sole = {0.01, leg == GaitLeg::left ? 0.02 : -0.02, -0.54};
      t.roll = roll;
      t.pitch = pitch;
      LegAngles a{};
      ASSERT_TRUE(ik.solve(leg, t, a));
      JointVector q = standing_pose(model);
      for (int k = 0; k < 6; ++k)
        q[ik.leg(leg).q_index[static_cast<std::size_t>(k)]] = a[static_cast<std::size_t>(k)];
      forward_kinematics(model, kin, q);
      const Foot foot = leg == GaitLeg::left ? Foot::left : Foot::right;
      const Transform& X = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(foot))];
      const Eigen::Matrix3d expected = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                           .toRotationMatrix();
      EXPECT_LT((X.R - expected).norm(), 1e-9) << roll << " " << pitch;
      EXPECT_LT((X.p - ik.leg(leg).hip_in_trunk -
                 Eigen::Vector3d(t.p_hip_sole[0], t.p_hip_sole[1], t.p_hip_sole[2]))
                    .norm(),
                1e-9);
    }
  }
}

TEST(ModelLegIk, BalanceConfigGeometryMatchesTheModel) {
  const RobotModel model = RobotModel::load(kUrdf, kRobot);
  const ModelLegIk ik(model);
  const BalanceConfig c = load_balance_config(kBalance);
  EXPECT_NEAR(c.gait.hip_width, ik.hip_width(), 1e-9);
  // The stepping leg height is the standing pose's hip-to-sole height (bent knees), within 1 cm.
  KinematicsData kin(model);
  forward_kinematics(model, kin, standing_pose(model));
  const Transform& X = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(Foot::left))];
  const double standing_leg_height = ik.leg(GaitLeg::left).hip_in_trunk.z() - X.p.z();
  EXPECT_NEAR(c.gait.leg_height, standing_leg_height, 0.01);
  // The nominal step size is the hip width (feet under the hips).
  EXPECT_NEAR(c.controller.nominal_step_size, ik.hip_width(), 1e-9);
}

TEST(ModelLegIk, BalanceStageWithTheModelIkIsAllocationFree) {
  const RobotModel model = RobotModel::load(kUrdf, kRobot);
  const ModelLegIk ik(model);
  BalanceConfig c = load_balance_config(kBalance);
  c.startup_open_loop_steps = 0;
  BalanceStage stage(c, ik, ik.leg_joints());
  JointVector q = standing_pose(model);
  const CaptureStepParams& p = c.controller;
  LipState s{p.delta, -p.omega * std::sqrt(p.delta * p.delta - p.alpha * p.alpha)};
  stage.reset(0.0, 1);
  capstep::test::AllocationScope scope;
  for (int i = 1; i < 3000; ++i) {
    const BalanceOutput& o =
        stage.update({i * 1e-3, s.y, s.ydot}, q.data(), static_cast<std::size_t>(q.size()));
    EXPECT_TRUE(o.ik_ok);
    s = lip_propagate(s, p.omega, 1e-3);
    if (o.exchanged) s.y -= o.command.step_size;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(stage.output().steps, 5u);
}

}  // namespace
}  // namespace capstep::control
