// Every per-cycle function of the model, kinematics and estimation code runs without a heap
// allocation (counted by rt's allocation counter: operator new and malloc interposition).
#include <gtest/gtest.h>

#include <vector>

#include "control/estimation/attitude_estimator.hpp"
#include "control/kinematics/forward_kinematics.hpp"
#include "control/kinematics/leg_ik.hpp"
#include "control/kinematics/sincos.hpp"
#include "control/kinematics/support_frame.hpp"
#include "rt/allocation_counter.hpp"

namespace capstep::control {
namespace {

TEST(LoopAllocation, CounterSeesAllocations) {
  ASSERT_TRUE(rt::allocation_counting_active());
  rt::AllocationScope scope;
  std::vector<double> v(100);
  EXPECT_GT(scope.allocations(), 0u);  // so the zero counts below mean something
}

TEST(LoopAllocation, KinematicsAndEstimationAllocateNothing) {
  const RobotModel m = RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                        std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  KinematicsData kin(m);
  SupportFrameData support;
  RobotState state(m);
  state.q = standing_pose(m);
  const LegIkModel leg = make_leg_ik_model(m, Foot::left);
  const AttitudeEstimatorModel em = make_attitude_estimator_model(m);
  AttitudeEstimatorData est;
  ImuSample imu;
  imu.valid = true;
  imu.stale = false;
  imu.acc_in_imu_m_s2 = {0.3, -0.2, 9.7};
  imu.gyro_in_imu_rad_s = {0.01, 0.02, -0.01};
  imu.mag_in_imu = {0.25, 0.01, -0.43};
  std::array<double, 6> angles{};
  std::array<double, kMaxDof> s{}, c{};
  Transform X_hip_sole;
  X_hip_sole.p = Eigen::Vector3d(0.02, 0.01, -0.55);

  rt::AllocationScope scope;
  for (int cycle = 0; cycle < 100; ++cycle) {
    state.q[3] = 0.7 + 0.001 * cycle;
    state.dq[3] = 0.1;
    sincos_batch(state.q.data(), s.data(), c.data(), m.dof());
    forward_kinematics(m, kin, state.q);
    center_of_mass(m, kin);
    forward_kinematics(m, kin, state.q, state.dq);
    center_of_mass_velocity(m, kin);
    update_attitude(em, est, imu, 0.001);
    state.R_world_trunk = est.R_world_trunk;
    state.omega_trunk_in_trunk = est.omega_trunk_in_trunk;
    update_support_foot(m, kin, state.R_world_trunk, 0.005, support);
    com_in_support_frame(m, kin, state.R_world_trunk, state.omega_trunk_in_trunk, 0.001, 0.005, support);
    update_proprioception(m, state, 0.001, kin, support);
    leg_ik(leg, X_hip_sole, angles);
    leg_ik_in_trunk(leg, kin.X_trunk_link[static_cast<std::size_t>(m.sole_link(Foot::left))], state.q);
    (void)tilt_compensated_heading(state.R_world_trunk, Eigen::Vector3d(0.2, 0.1, -0.4), 0.05);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(scope.deallocations(), 0u);
  EXPECT_TRUE(est.initialised);
}

}  // namespace
}  // namespace capstep::control
