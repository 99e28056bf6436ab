// The robot cycle closed over the simulated robot in lockstep (sim/lockstep_rig.hpp): the set-up
// of `capstep identify`, the push experiment and the latency workload.
#include "sim/lockstep_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rt/allocation_counter.hpp"
#include "tests/sim/robot_fixture.hpp"

namespace capstep::sim {
namespace {

control::BalanceConfig shipped_balance(control::BalanceMode mode) {
  control::BalanceConfig c =
      control::load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  c.mode = mode;
  return c;
}

LockstepRig make_rig(control::BalanceMode mode, std::uint64_t seed = 3) {
  return LockstepRig(testing::shipped_model(), shipped_balance(mode), testing::shipped_sim_config(),
                     seed);
}

TEST(LockstepRig, StepAllocatesNothingAfterWarmUp) {
  LockstepRig rig = make_rig(control::BalanceMode::timing_step_learning);
  ASSERT_TRUE(rig.run_for(0.5));
  rig.cycle().set_walking(true);
  ASSERT_TRUE(rig.run_for(1.0));
  rt::AllocationScope scope;
  double sum_y = 0.0;
  const std::uint32_t steps_before = rig.cycle().record().steps;
  for (int i = 0; i < 2000; ++i) {
    rig.step();
    sum_y += rig.true_lateral_state().y_m;
  }
  ASSERT_TRUE(rig.run_for(0.5));
  rig.simulation().push_impulse(Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sum_y));
  EXPECT_GT(rig.cycle().record().steps, steps_before + 3) << "the rig did not step";
}

TEST(LockstepRig, SameSeedGivesTheSameRun) {
  LockstepRig a = make_rig(control::BalanceMode::timing_step, 5);
  LockstepRig b = make_rig(control::BalanceMode::timing_step, 5);
  for (LockstepRig* r : {&a, &b}) {
    r->run_for(0.5);
    r->cycle().set_walking(true);
    r->run_for(1.5);
    r->simulation().push_impulse(Eigen::Vector3d(0.0, -2.0, 0.0));
    r->run_for(1.0);
  }
  EXPECT_EQ(a.cycle().record().t_s, b.cycle().record().t_s);
  EXPECT_EQ(a.cycle().record().y_m, b.cycle().record().y_m);
  EXPECT_EQ(a.true_lateral_state().y_m, b.true_lateral_state().y_m);
  EXPECT_EQ(a.true_lateral_state().ydot_m_s, b.true_lateral_state().ydot_m_s);
  EXPECT_EQ(a.simulation().time_s(), b.simulation().time_s());
}

// Standing on both feet: the CoM lies between the soles, to the left of the right sole (+y) and to
// the right of the left sole, and the controller's estimate sees the same.
TEST(LockstepRig, TrueLateralStateIsInTheSupportSoleFrame) {
  LockstepRig rig = make_rig(control::BalanceMode::timing);
  ASSERT_TRUE(rig.run_for(1.0));
  const control::CycleRecord& r = rig.cycle().record();
  ASSERT_EQ(r.support_sign, 1) << "the rig stands on the right foot at the start";
  const SupportSoleTruth truth(testing::shipped_model(), rig.simulation());
  const LateralState right = truth(rig.simulation(), +1);
  const LateralState left = truth(rig.simulation(), -1);
  EXPECT_EQ(rig.true_lateral_state().y_m, right.y_m);
  EXPECT_GT(right.y_m, 0.03);
  EXPECT_LT(left.y_m, -0.03);
  EXPECT_NEAR(right.y_m + left.y_m, 0.0, 0.01) << "the standing pose is symmetric";
  EXPECT_NEAR(right.ydot_m_s, 0.0, 0.01) << "standing still";
  EXPECT_NEAR(double{r.y_m}, right.y_m, 0.01) << "the estimate disagrees with the ground truth";
}

// An impulse J at the CoM changes the CoM velocity by J / M at once (sim/simulation.hpp), seen in
// the support sole's frame whatever the support foot.
TEST(LockstepRig, ImpulseChangesTheTrueLateralVelocityByJOverM) {
  LockstepRig rig = make_rig(control::BalanceMode::timing);
  ASSERT_TRUE(rig.run_for(1.0));
  const double M = rig.simulation().world().total_mass();
  const SupportSoleTruth truth(testing::shipped_model(), rig.simulation());
  for (int sign : {+1, -1}) {
    const double before = truth(rig.simulation(), sign).ydot_m_s;
    rig.simulation().push_impulse(Eigen::Vector3d(0.0, 2.5, 0.0));
    const double after = truth(rig.simulation(), sign).ydot_m_s;
    EXPECT_NEAR(after - before, 2.5 / M, 1e-3 * 2.5 / M) << "support " << sign;
    rig.simulation().push_impulse(Eigen::Vector3d(0.0, -2.5, 0.0));
  }
}

TEST(LockstepRig, ResetAfterAFallStandsTheRobotUpAgain) {
  LockstepRig rig = make_rig(control::BalanceMode::timing);
  ASSERT_TRUE(rig.run_for(0.5));
  rig.cycle().set_walking(true);
  ASSERT_TRUE(rig.run_for(1.0));
  rig.simulation().push_impulse(Eigen::Vector3d(0.0, 40.0, 0.0));
  EXPECT_FALSE(rig.run_for(5.0)) << "a 40 N s push did not tip the robot over";
  ASSERT_TRUE(rig.fell());
  const double t_fall = rig.simulation().time_s();
  {
    rt::AllocationScope scope;
    rig.reset_after_fall();
    EXPECT_EQ(scope.allocations(), 0u) << "reset_after_fall";
  }
  EXPECT_FALSE(rig.fell());
  EXPECT_FALSE(rig.cycle().walking());
  EXPECT_GE(rig.simulation().time_s(), t_fall) << "simulated time runs on after a fall";
  ASSERT_TRUE(rig.run_for(1.0)) << "fell while standing after the reset";
  const GroundTruth gt = rig.simulation().ground_truth();
  EXPECT_LT(gt.trunk_tilt_rad, 0.1);
  EXPECT_LT(gt.com_in_world.head<2>().norm(), 0.05) << "not back at the start";
  EXPECT_EQ(rig.cycle().record().steps, 0u);
  rig.cycle().set_walking(true);
  EXPECT_TRUE(rig.run_for(5.0)) << "fell while stepping after the reset";
  EXPECT_GT(rig.cycle().record().steps, 5u);
}

}  // namespace
}  // namespace capstep::sim
