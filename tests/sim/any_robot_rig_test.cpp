// The second robot (tests/models) in the robot's own cycle on the simulator, with the configs
// `capstep init` derives from its model: it stands, steps, and the cycle (numerical leg IK
// included) allocates nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "control/balance/balance_config.hpp"
#include "control/balance/balance_skeleton.hpp"
#include "control/kinematics/robot_geometry.hpp"
#include "rt/allocation_counter.hpp"
#include "sim/lockstep_rig.hpp"
#include "tests/models/kidsize_paths.hpp"
#include "tests/sim/robot_fixture.hpp"

namespace capstep::sim {
namespace {

const control::RobotModel& kidsize() {
  static const control::RobotModel m =
      control::RobotModel::load(test::kKidsizeUrdf, test::kKidsizeRobotYaml);
  return m;
}

TEST(AnyRobotRig, TheSecondRobotStepsAndItsCycleAllocatesNothing) {
  const control::RobotGeometry g = control::measure_robot_geometry(kidsize());
  const control::BalanceConfig balance = control::parse_balance_config(
      control::make_balance_skeleton(g, test::kKidsizeUrdf), "balance.yaml");
  SimConfig sim = testing::shipped_sim_config();
  sim.servo.model_gains.clear();  // the shipped robot's per-model gains (as capstep init does)
  LockstepRig rig(kidsize(), balance, sim, 3);
  EXPECT_EQ(rig.cycle().leg_ik().solver(), control::LegIkSolver::numeric);
  ASSERT_TRUE(rig.run_for(1.0)) << "fell standing";
  rig.cycle().set_walking(true);
  ASSERT_TRUE(rig.run_for(2.0)) << "fell starting to step";
  const std::uint32_t steps_before = rig.cycle().record().steps;
  int ik_clamped = 0;
  rt::AllocationScope scope;
  for (int i = 0; i < 3000; ++i) {
    rig.step();
    if ((rig.cycle().record().flags & control::kCycleIkClamped) != 0) ++ik_clamped;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(scope.deallocations(), 0u);
  EXPECT_FALSE(rig.fell());
  EXPECT_GT(rig.cycle().record().steps, steps_before + 6) << "the rig did not step";
  EXPECT_EQ(ik_clamped, 0) << "gait targets out of the legs' reach";
}

}  // namespace
}  // namespace capstep::sim
