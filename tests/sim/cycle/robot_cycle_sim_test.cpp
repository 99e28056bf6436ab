// The robot cycle closed over the in-process simulation: the same code the robot process runs.
#include "control/cycle/robot_cycle.hpp"

#include <gtest/gtest.h>

#include "rt/allocation_counter.hpp"
#include "sim/model_adapter.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"

namespace capstep {
namespace {

struct Rig {
  control::RobotModel model = control::RobotModel::load(
      CAPSTEP_SOURCE_DIR "/models/teensize.urdf", CAPSTEP_SOURCE_DIR "/config/robot.yaml");
  control::BalanceConfig balance =
      control::load_balance_config(CAPSTEP_SOURCE_DIR "/config/balance.yaml");
  sim::SimConfig sim_config = sim::load_sim_config(CAPSTEP_SOURCE_DIR "/config/sim.yaml");
  sim::RobotDescription description = sim::describe_robot(model);
  sim::Simulation simulation{description, sim_config};
  sim::SimulatedHardware hardware{simulation,
                                  {sim::Pacing::lockstep, 1.0 / model.config().servo_rate_hz}};
  control::RobotCycle cycle{model, balance};
  SensorFrame frame;
  ActuatorCommand command;

  explicit Rig(control::BalanceMode mode, std::uint64_t seed = 7) {
    cycle.balance().set_mode(mode);
    simulation.reset(seed);
    hardware.configure();
    hardware.activate();
  }
  /// Runs `seconds`; returns false as soon as the robot falls.
  bool run(double seconds) {
    const auto cycles = static_cast<int>(seconds * model.config().servo_rate_hz);
    for (int i = 0; i < cycles; ++i) {
      hardware.read(frame, 0);
      cycle.update(frame, command);
      hardware.write(command, 0);
      if (simulation.fall() != sim::FallReason::none) return false;
    }
    return true;
  }
};

void stands_then_steps(std::initializer_list<control::BalanceMode> modes) {
  for (auto mode : modes)
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    Rig rig(mode, seed);
    ASSERT_TRUE(rig.run(1.0)) << to_string(mode) << " fell while standing";
    rig.cycle.set_walking(true);
    ASSERT_TRUE(rig.run(20.0)) << to_string(mode) << " fell while stepping, after "
                              << rig.cycle.record().steps << " steps";
    EXPECT_GT(rig.cycle.record().steps, 30u) << to_string(mode);
    const double drift = rig.simulation.ground_truth().com_in_world.head<2>().norm();
    // The feet creep forward on the ground (0.10-0.15 m in 20 s without the sagittal foot
    // placement, 0.16-0.28 m with it: the leg odometry that pulls the robot back cannot see slip).
    EXPECT_LT(drift, 0.4) << to_string(mode) << ": walked away while stepping on the spot";
  }
}

// All four controllers, with the gait's sagittal foot placement (before it, every feedback
// controller fell forward or backward within 30 s on some seed).
TEST(RobotCycleSim, StandsThenStepsOnTheSpotWithoutFalling) {
  stands_then_steps({control::BalanceMode::open_loop, control::BalanceMode::timing,
                     control::BalanceMode::timing_step,
                     control::BalanceMode::timing_step_learning});
}

TEST(RobotCycleSim, CycleAllocatesNothingAfterWarmUp) {
  Rig rig(control::BalanceMode::timing_step_learning);
  rig.cycle.set_walking(true);
  ASSERT_TRUE(rig.run(1.0));
  rt::AllocationScope scope;
  for (int i = 0; i < 2000; ++i) {
    rig.hardware.read(rig.frame, 0);
    rig.cycle.update(rig.frame, rig.command);
    rig.hardware.write(rig.command, 0);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace capstep

namespace capstep {
namespace {
TEST(RobotCycleSim, PushAndFallResetAllocateNothing) {
  Rig rig(control::BalanceMode::timing_step_learning);
  rig.cycle.set_walking(true);
  rig.run(1.0);
  {
    rt::AllocationScope scope;
    rig.simulation.push_impulse(Eigen::Vector3d(0, 3, 0));
    EXPECT_EQ(scope.allocations(), 0u) << "push_impulse";
  }
  rig.run(0.2);
  {
    rt::AllocationScope scope;
    rig.simulation.reset_to_standing();
    EXPECT_EQ(scope.allocations(), 0u) << "reset_to_standing";
  }
  {
    rt::AllocationScope scope;
    rig.cycle.reset();
    EXPECT_EQ(scope.allocations(), 0u) << "cycle.reset";
  }
}
}  // namespace
}  // namespace capstep
