// The simulated hardware as the loop sees it: device quantisation and units, joint order,
// lockstep advance, real-time pacing, and an allocation-free read/write cycle.
#include "sim/simulated_hardware.hpp"

#include "rt/allocation_counter.hpp"
#include "rt/clock.hpp"
#include "sim/stepping_pattern.hpp"
#include "tests/sim/robot_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <numbers>

namespace capstep::sim {
namespace {

using testing::shipped_robot;
using testing::shipped_sim_config;

ActuatorCommand standing_command(const RobotDescription& r) {
  ActuatorCommand cmd{};
  cmd.joint_count = static_cast<std::uint32_t>(r.joints.size());
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    cmd.q_goal_rad[j] = r.standing_q_rad[j];
    cmd.stiffness[j] = 1.0;
  }
  return cmd;
}

bool multiple_of(double v, double lsb) { return std::abs(v / lsb - std::round(v / lsb)) < 1e-6; }

TEST(SimulatedHardware, ReadsAreQuantisedLikeTheDevicesInModelJointOrder) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  SimulatedHardware hw(sim, SimulatedHardwareOptions{});
  hw.configure();
  hw.activate();
  const ActuatorCommand cmd = standing_command(shipped_robot());
  SensorFrame f{};
  for (int k = 0; k < 300; ++k) {
    hw.read(f, 0);
    hw.write(cmd, 0);
  }
  hw.read(f, 0);
  ASSERT_EQ(f.joint_count, shipped_robot().joints.size());
  for (std::size_t j = 0; j < f.joint_count; ++j) {
    EXPECT_TRUE(multiple_of(f.q_rad[j], 2.0 * std::numbers::pi / 4096.0)) << j;
    EXPECT_TRUE(multiple_of(f.dq_rad_s[j], 0.229 * 2.0 * std::numbers::pi / 60.0)) << j;
    EXPECT_TRUE(multiple_of(f.current_a[j], 3.36e-3)) << j;
    EXPECT_TRUE(multiple_of(f.voltage_v[j], 0.1)) << j;
    EXPECT_EQ(f.temperature_c[j], std::round(f.temperature_c[j])) << j;
    EXPECT_EQ(f.status[j], JointStatus::ok);
    // Standing angle read back within two ticks (the servo's own deflection under load).
    EXPECT_NEAR(f.q_rad[j], cmd.q_goal_rad[j], 0.05) << shipped_robot().joints[j].name;
  }
  EXPECT_NEAR(f.voltage_v[0], 12.0, 1.0);
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_TRUE(multiple_of(f.imu.acc_in_imu_m_s2[a], 1.0 / 256.0));
    EXPECT_TRUE(multiple_of(f.imu.gyro_in_imu_rad_s[a], 1.0 / 512.0));
  }
  EXPECT_NEAR(f.imu.acc_in_imu_m_s2[2], 9.81, 0.3);  // upright trunk: +g up
  // The knees carry the robot: their servos draw current.
  const int knee = shipped_robot().find_joint("left_knee");
  EXPECT_GT(std::abs(f.current_a[static_cast<std::size_t>(knee)]), 0.05);
}

TEST(SimulatedHardware, LockstepAdvancesExactlyOneControlPeriodPerWrite) {
  SimConfig c = shipped_sim_config();
  c.physics.step_s = 0.0005;
  Simulation sim(shipped_robot(), c);
  SimulatedHardwareOptions o;
  o.control_period_s = 0.002;
  SimulatedHardware hw(sim, o);
  hw.configure();
  EXPECT_EQ(hw.steps_per_period(), 4);
  hw.activate();
  SensorFrame f{};
  const ActuatorCommand cmd = standing_command(shipped_robot());
  hw.read(f, 0);
  const std::int64_t t0 = f.stamp_ns;
  for (int k = 0; k < 25; ++k) {
    hw.write(cmd, 0);
    hw.read(f, 0);
  }
  EXPECT_EQ(f.stamp_ns - t0, 25 * 2'000'000);
  EXPECT_NEAR(sim.time_s(), 0.05, 1e-12);
  SimulatedHardwareOptions bad;
  bad.control_period_s = 0.0013;
  SimulatedHardware hw_bad(sim, bad);
  EXPECT_THROW(hw_bad.configure(), std::invalid_argument);
}

TEST(SimulatedHardware, RealTimeModeFollowsTheWallClock) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  SimulatedHardwareOptions o;
  o.pacing = Pacing::real_time;
  SimulatedHardware hw(sim, o);
  hw.configure();
  hw.activate();
  const ActuatorCommand cmd = standing_command(shipped_robot());
  SensorFrame f{};
  const std::int64_t start = rt::monotonic_now_ns();
  for (int k = 0; k < 50; ++k) {
    const std::int64_t now = rt::monotonic_now_ns();
    hw.read(f, now + 10'000'000);
    hw.write(cmd, now + 10'000'000);
    const timespec ts{0, 2'000'000};
    nanosleep(&ts, nullptr);
  }
  const double wall = static_cast<double>(rt::monotonic_now_ns() - start) * 1e-9;
  // Never ahead of the wall clock; behind only by what the deadline did not allow.
  EXPECT_LE(sim.time_s(), wall + 0.001);
  EXPECT_GT(sim.time_s(), 0.05);
  if (hw.lag_events() == 0) {
    EXPECT_GT(sim.time_s(), wall - 0.01);
  }
}

TEST(SimulatedHardware, ReadWriteCycleIsAllocationFree) {
  ASSERT_TRUE(rt::allocation_counting_active());
  Simulation sim(shipped_robot(), shipped_sim_config());
  SimulatedHardware hw(sim, SimulatedHardwareOptions{});
  hw.configure();
  hw.activate();
  const SteppingInPlace pattern(shipped_robot(), SteppingParams{});
  ActuatorCommand cmd{};
  SensorFrame f{};
  for (int k = 0; k < 500; ++k) {  // warm-up: ODE sizes its step arena and contact stacks
    hw.read(f, 0);
    pattern.command(k * 0.001, cmd);
    hw.write(cmd, 0);
  }
  rt::AllocationScope scope;
  for (int k = 500; k < 2500; ++k) {  // contacts come and go while the legs lift
    hw.read(f, 0);
    pattern.command(k * 0.001, cmd);
    hw.write(cmd, 0);
    sim.ground_truth();
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_EQ(scope.deallocations(), 0U);
}

}  // namespace
}  // namespace capstep::sim
