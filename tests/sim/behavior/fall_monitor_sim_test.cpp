// The fall monitor on the simulated robot, fed only the cycle's estimated attitude (as on the real
// robot): a push forward is detected as a fall before any link but a foot touches the ground, and
// once still the robot lies prone; a push backwards ends supine. Allocation-free in the loop.
#include <gtest/gtest.h>

#include <string>

#include "control/behavior/fall_monitor.hpp"
#include "rt/allocation_counter.hpp"
#include "sim/lockstep_rig.hpp"
#include "tests/sim/robot_fixture.hpp"

namespace capstep::sim {
namespace {

struct FallRun {
  double detected_s = -1.0;  ///< the monitor said falling
  double impact_s = -1.0;    ///< the first non-foot contact (ground truth)
  control::FallPhase end = control::FallPhase::upright;
  std::size_t allocations = 0;
};

FallRun push_over(double impulse_x_n_s, std::uint64_t seed) {
  const control::FallConfig fc =
      control::load_fall_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/falls.yaml");
  control::BalanceConfig bc =
      control::load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  LockstepRig rig(testing::shipped_model(), bc, testing::shipped_sim_config(), seed);
  control::FallMonitorState fm;
  FallRun r;
  EXPECT_TRUE(rig.run_for(1.0));
  rig.simulation().push_impulse(Eigen::Vector3d(impulse_x_n_s, 0.0, 0.0));
  rt::AllocationScope scope;
  for (long i = 0; i < rig.periods(4.0); ++i) {
    rig.step();
    const auto& att = rig.cycle().attitude();
    control::update_fall_monitor(fc, fm, att.R_world_trunk, att.omega_trunk_in_trunk,
                                 rig.period_s());
    const double t = rig.simulation().time_s();
    if (r.detected_s < 0.0 && fm.phase == control::FallPhase::falling) r.detected_s = t;
    if (r.impact_s < 0.0 && rig.simulation().world().contacts().other_points > 0) r.impact_s = t;
  }
  r.allocations = scope.allocations();
  r.end = fm.phase;
  return r;
}

TEST(FallMonitorInSim, APushForwardIsSeenBeforeImpactAndEndsProne) {
  const FallRun r = push_over(25.0, 4);
  ASSERT_GT(r.impact_s, 0.0) << "the push did not tip the robot over";
  ASSERT_GT(r.detected_s, 0.0);
  EXPECT_LT(r.detected_s, r.impact_s - 0.05)
      << "detected at " << r.detected_s << " s, impact at " << r.impact_s << " s";
  EXPECT_EQ(r.end, control::FallPhase::lying_prone) << control::to_string(r.end);
  EXPECT_EQ(r.allocations, 0U);
  std::printf("forward: detected %.3f s, impact %.3f s\n", r.detected_s, r.impact_s);
}

TEST(FallMonitorInSim, APushBackwardsEndsSupine) {
  const FallRun r = push_over(-25.0, 5);
  ASSERT_GT(r.impact_s, 0.0) << "the push did not tip the robot over";
  EXPECT_LT(r.detected_s, r.impact_s - 0.05);
  EXPECT_EQ(r.end, control::FallPhase::lying_supine) << control::to_string(r.end);
  std::printf("backward: detected %.3f s, impact %.3f s\n", r.detected_s, r.impact_s);
}

TEST(FallMonitorInSim, SteppingWithARecoveredPushIsNoFall) {
  const control::FallConfig fc =
      control::load_fall_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/falls.yaml");
  LockstepRig rig(
      testing::shipped_model(),
      control::load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml"),
      testing::shipped_sim_config(), 6);
  control::FallMonitorState fm;
  ASSERT_TRUE(rig.run_for(0.5));
  rig.cycle().set_walking(true);
  double max_tilt = 0.0;
  for (long i = 0; i < rig.periods(8.0); ++i) {
    if (i == rig.periods(3.0)) rig.simulation().push_impulse(Eigen::Vector3d(0.0, 2.0, 0.0));
    rig.step();
    const auto& att = rig.cycle().attitude();
    control::update_fall_monitor(fc, fm, att.R_world_trunk, att.omega_trunk_in_trunk,
                                 rig.period_s());
    max_tilt = std::max(max_tilt, fm.tilt_rad);
  }
  ASSERT_FALSE(rig.fell());
  EXPECT_EQ(fm.falls, 0U) << "max tilt " << max_tilt << " rad";
  EXPECT_EQ(fm.phase, control::FallPhase::upright);
}

}  // namespace
}  // namespace capstep::sim
