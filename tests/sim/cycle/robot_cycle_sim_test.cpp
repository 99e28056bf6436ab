// The robot cycle closed over the in-process simulation: the same code the robot process runs.
#include "control/cycle/robot_cycle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

// Seeds 1-3, 1 s standing, then 20 s stepping. Returns the seeds that fell while stepping.
int falls_while_stepping(control::BalanceMode mode) {
  int falls = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(::testing::Message() << to_string(mode) << " seed " << seed);
    Rig rig(mode, seed);
    EXPECT_TRUE(rig.run(1.0)) << "fell while standing";
    rig.cycle.set_walking(true);
    if (!rig.run(20.0)) {
      ++falls;
      continue;
    }
    EXPECT_GT(rig.cycle.record().steps, 30u);
    const double drift = rig.simulation.ground_truth().com_in_world.head<2>().norm();
    // Each swing foot lands ~1 cm ahead of its command (the loaded legs give), which the leg
    // odometry that pulls the robot back does not see: 0.07-0.08 m in 20 s open loop, 0.16-0.30
    // m with the step-size controllers, 0.49-0.58 m with timing alone (docs/capture_steps.md).
    EXPECT_LT(drift, 0.7) << "walked away while stepping on the spot";
  }
  return falls;
}

// No controller falls on these seeds (nor in 6 x 60 s, docs/capture_steps.md). Before the
// servos' reflected rotor inertia the swing foot flapped in the air, and the open loop and timing
// alone tripped on one seed in three.
TEST(RobotCycleSim, StandsThenStepsOnTheSpotWithoutFalling) {
  EXPECT_EQ(falls_while_stepping(control::BalanceMode::timing_step), 0);
  EXPECT_EQ(falls_while_stepping(control::BalanceMode::timing_step_learning), 0);
  EXPECT_EQ(falls_while_stepping(control::BalanceMode::open_loop), 0);
  EXPECT_EQ(falls_while_stepping(control::BalanceMode::timing), 0);
}

// Stopping, the robot stands where its feet landed (0.125 m apart, not the standing pose's 0.16
// m): holding the standing pose made the legs push against each other through the ground, and a
// hip roll servo stalled and overheated (49 -> 80 C in 60 s; it now cools).
TEST(RobotCycleSim, StopsWhereItsFeetAreAndTheHipsCool) {
  Rig rig(control::BalanceMode::timing_step, 1);
  ASSERT_TRUE(rig.run(1.0));
  rig.cycle.set_walking(true);
  ASSERT_TRUE(rig.run(10.0));
  // Stop with both feet down, as the thermal guard does.
  for (int i = 0; i < 2000 && (rig.cycle.record().flags & control::kCycleExchanged) == 0; ++i) {
    ASSERT_TRUE(rig.run(0.001));
  }
  rig.cycle.set_walking(false);
  ASSERT_TRUE(rig.run(2.0)) << "fell after stopping";
  EXPECT_TRUE(rig.cycle.has_stance());
  const int hips[2] = {rig.model.find_joint("left_hip_roll"), rig.model.find_joint("right_hip_roll")};
  double temp_before = 0.0, current = 0.0;
  for (const int j : hips) temp_before = std::max(temp_before, rig.frame.temperature_c[static_cast<std::size_t>(j)]);
  ASSERT_TRUE(rig.run(20.0)) << "fell while standing";
  double temp_after = 0.0;
  for (const int j : hips) {
    temp_after = std::max(temp_after, rig.frame.temperature_c[static_cast<std::size_t>(j)]);
    current = std::max(current, std::abs(rig.frame.current_a[static_cast<std::size_t>(j)]));
  }
  EXPECT_LT(current, 2.0) << "a hip roll servo pushes against the other leg (stall 5.2 A)";
  EXPECT_LE(temp_after, temp_before) << "the hip roll servos warm up while standing";
}

// A servo at thermal.stop_walking_c (forced here) stops the gait at its next support exchange;
// a start while it is hot waits; when that servo is at resume_walking_c the robot walks on.
TEST(RobotCycleSim, ThermalGuardStandsAtAnExchangeAndWalksOnWhenCool) {
  Rig rig(control::BalanceMode::timing_step, 2);
  ASSERT_TRUE(rig.run(1.0));
  rig.cycle.set_walking(true);
  ASSERT_TRUE(rig.run(5.0));
  const auto hip = static_cast<std::size_t>(rig.model.find_joint("left_hip_roll"));
  const control::ThermalParams& th = rig.model.config().thermal;
  double forced = th.stop_walking_c;
  auto step = [&](int cycles) {
    for (int i = 0; i < cycles; ++i) {
      rig.hardware.read(rig.frame, 0);
      rig.frame.temperature_c[hip] = forced;
      rig.cycle.update(rig.frame, rig.command);
      rig.hardware.write(rig.command, 0);
      if (rig.simulation.fall() != sim::FallReason::none) return false;
    }
    return true;
  };
  ASSERT_TRUE(step(1));
  EXPECT_TRUE(rig.cycle.thermal_hold());
  EXPECT_TRUE(rig.cycle.record().flags & control::kCycleThermalHold);
  int cycles_to_stop = 0;
  while (rig.cycle.walking() && cycles_to_stop < 2000) {
    ASSERT_TRUE(step(1));
    ++cycles_to_stop;
  }
  EXPECT_FALSE(rig.cycle.walking());
  EXPECT_LE(cycles_to_stop, 1000) << "stops within one step";
  ASSERT_TRUE(step(3000)) << "fell while standing";
  rig.cycle.set_walking(true);  // asked to walk while hot: waits
  ASSERT_TRUE(step(500));
  EXPECT_FALSE(rig.cycle.walking());
  forced = th.resume_walking_c;
  ASSERT_TRUE(step(2));
  EXPECT_FALSE(rig.cycle.thermal_hold());
  EXPECT_TRUE(rig.cycle.walking());
  ASSERT_TRUE(step(5000)) << "fell after walking on";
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
