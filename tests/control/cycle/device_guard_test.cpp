// The device guard on synthetic frames, and the robot cycle's reaction to it: a silent servo or
// IMU, a servo's hardware error and a low supply stop the walk in the cycle they are judged and
// let it resume when they clear (a hardware error only after the operator clears it).
#include "control/cycle/device_guard.hpp"

#include <gtest/gtest.h>

#include "control/balance/balance_config.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "tests/control/balance/allocation_probe.hpp"

namespace capstep::control {
namespace {

constexpr double kPeriod = 0.001;

SensorFrame healthy_frame(std::size_t joints) {
  SensorFrame f;
  f.joint_count = static_cast<std::uint32_t>(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    f.status[j] = JointStatus::ok;
    f.voltage_v[j] = 12.0;
    f.temperature_c[j] = 40.0;
  }
  f.imu.valid = true;
  f.imu.stale = false;
  f.imu.acc_in_imu_m_s2 = {0.0, 0.0, 9.81};
  return f;
}

TEST(DeviceGuard, HealthyFrameIsNoFault) {
  DeviceGuard g(FaultParams{});
  g.update(healthy_frame(20), kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
  EXPECT_FALSE(g.stop_walking());
  EXPECT_FALSE(g.supply_warning());
  EXPECT_FALSE(g.temperature_warning());
  EXPECT_DOUBLE_EQ(g.supply_v(), 12.0);
}

TEST(DeviceGuard, ServoSilentLongerThanTheLimitStopsAndAnsweringClears) {
  FaultParams p;
  p.joint_silent_stop_s = 0.05;
  DeviceGuard g(p);
  SensorFrame f = healthy_frame(20);
  f.status[7] = JointStatus::stale;
  f.age_cycles[7] = 49;  // 49 ms: its last value is still held
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
  f.age_cycles[7] = 51;
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::joint_silent);
  EXPECT_EQ(g.fault_joint(), 7);
  f.status[7] = JointStatus::ok;
  f.age_cycles[7] = 0;
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
  f.status[3] = JointStatus::missing;  // the driver gave up on it: at once
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::joint_silent);
  EXPECT_EQ(g.fault_joint(), 3);
  EXPECT_EQ(g.faults_seen(), 2u);
}

TEST(DeviceGuard, HardwareErrorIsLatchedUntilCleared) {
  DeviceGuard g(FaultParams{});
  SensorFrame f = healthy_frame(20);
  f.hardware_error_bits[12] = 0x04;  // overheating
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::joint_hardware_error);
  EXPECT_EQ(g.fault_joint(), 12);
  f.hardware_error_bits[12] = 0;  // the bits went away, but nobody cleared the alert
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::joint_hardware_error);
  g.clear_hardware_errors();
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
  f.status[12] = JointStatus::hardware_error;  // a servo that still reports it latches again
  g.update(f, kPeriod);
  g.clear_hardware_errors();
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::joint_hardware_error);
}

// A sagging supply flags the input voltage bit on every servo for a moment: that is the supply
// check's to judge, not a servo fault to latch.
TEST(DeviceGuard, TheInputVoltageBitAloneIsNotAServoFault) {
  DeviceGuard g(FaultParams{});
  SensorFrame f = healthy_frame(20);
  for (std::size_t j = 0; j < 20; ++j) {
    f.hardware_error_bits[j] = 0x01;
    f.status[j] = JointStatus::hardware_error;
  }
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
  f.hardware_error_bits[3] = 0x21;  // overload as well: a fault
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::joint_hardware_error);
  EXPECT_EQ(g.fault_joint(), 3);
}

TEST(DeviceGuard, ImuSilentAfterTheLimit) {
  FaultParams p;
  p.imu_silent_stop_s = 0.1;
  DeviceGuard g(p);
  SensorFrame f = healthy_frame(20);
  f.imu.stale = true;
  f.imu.age_cycles = 100;
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
  f.imu.age_cycles = 101;
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::imu_silent);
  f.imu.valid = false;  // never a sample at all
  f.imu.age_cycles = 0;
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::imu_silent);
}

TEST(DeviceGuard, SupplyWarnsThenStopsAfterTheDebounceAndRecoversAboveTheWarning) {
  FaultParams p;
  p.supply_warn_v = 11.2;
  p.supply_stop_v = 10.5;
  p.supply_debounce_s = 0.5;
  DeviceGuard g(p);
  SensorFrame f = healthy_frame(20);
  for (std::size_t j = 0; j < 20; ++j) f.voltage_v[j] = 11.0;
  f.voltage_v[0] = 3.0;  // one bad reading does not move the median
  g.update(f, kPeriod);
  EXPECT_FALSE(g.supply_warning()) << "a moment below the warning level is a current peak";
  for (int i = 0; i < 500; ++i) g.update(f, kPeriod);  // held for the debounce
  EXPECT_TRUE(g.supply_warning());
  EXPECT_FALSE(g.stop_walking());
  for (std::size_t j = 1; j < 20; ++j) f.voltage_v[j] = 10.2;
  for (int i = 0; i < 499; ++i) g.update(f, kPeriod);  // a sag shorter than the debounce passes
  EXPECT_FALSE(g.stop_walking());
  for (int i = 0; i < 2; ++i) g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::supply_low);
  for (std::size_t j = 0; j < 20; ++j) f.voltage_v[j] = 11.0;  // above stop, below warn
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::supply_low);
  for (std::size_t j = 0; j < 20; ++j) f.voltage_v[j] = 11.5;
  g.update(f, kPeriod);
  EXPECT_EQ(g.fault(), DeviceFault::none);
}

TEST(DeviceGuard, HotServoWarns) {
  FaultParams p;
  p.temperature_warn_c = 70.0;
  DeviceGuard g(p);
  SensorFrame f = healthy_frame(20);
  f.temperature_c[5] = 71.0;
  g.update(f, kPeriod);
  EXPECT_TRUE(g.temperature_warning());
  EXPECT_FALSE(g.stop_walking());
}

TEST(DeviceGuard, UpdateDoesNotAllocate) {
  DeviceGuard g(FaultParams{});
  SensorFrame f = healthy_frame(20);
  f.status[2] = JointStatus::stale;
  f.age_cycles[2] = 1000;
  test::AllocationScope probe;
  for (int i = 0; i < 1000; ++i) g.update(f, kPeriod);
  EXPECT_EQ(probe.allocations(), 0u);
}

// The robot cycle on frames of a robot standing still in its standing pose: walking stops in the
// cycle a fault is judged and resumes by itself when it clears.
class RobotCycleFaults : public ::testing::Test {
 protected:
  RobotCycleFaults()
      : model_(RobotModel::load(CAPSTEP_SOURCE_DIR "/models/teensize.urdf",
                                CAPSTEP_SOURCE_DIR "/config/robot.yaml")),
        cycle_(model_, load_balance_config(CAPSTEP_SOURCE_DIR "/config/balance.yaml")) {
    frame_ = healthy_frame(model_.dof());
    for (std::size_t j = 0; j < model_.dof(); ++j) frame_.q_rad[j] = model_.standing_pose()[j];
  }
  void run(int cycles) {
    for (int i = 0; i < cycles; ++i) {
      ++n_;
      frame_.stamp_ns = n_ * 1'000'000;
      frame_.imu.sample_time_ns = frame_.stamp_ns;
      cycle_.update(frame_, cmd_);
    }
  }
  RobotModel model_;
  RobotCycle cycle_;
  SensorFrame frame_;
  ActuatorCommand cmd_;
  std::int64_t n_ = 0;
};

TEST_F(RobotCycleFaults, SilentServoStopsTheWalkAndItResumesWhenTheServoAnswers) {
  run(50);
  cycle_.set_walking(true);
  run(10);
  ASSERT_TRUE(cycle_.walking());
  frame_.status[4] = JointStatus::missing;
  run(1);
  EXPECT_FALSE(cycle_.walking());
  EXPECT_TRUE(cycle_.device_hold());
  EXPECT_TRUE(cycle_.record().flags & kCycleDeviceHold);
  EXPECT_EQ(cycle_.device_guard().fault_joint(), 4);
  cycle_.set_walking(true);  // asked again meanwhile: still waits
  run(20);
  EXPECT_FALSE(cycle_.walking());
  frame_.status[4] = JointStatus::ok;
  run(2);
  EXPECT_TRUE(cycle_.walking());
  EXPECT_FALSE(cycle_.device_hold());
}

TEST_F(RobotCycleFaults, SilentImuStopsTheWalkAtOnceAndAStopRequestIsKept) {
  run(50);
  cycle_.set_walking(true);
  run(10);
  frame_.imu.stale = true;
  for (int i = 0; i < 150 && cycle_.walking(); ++i) {
    frame_.imu.age_cycles = static_cast<std::uint32_t>(i);
    run(1);
  }
  EXPECT_FALSE(cycle_.walking());
  EXPECT_EQ(cycle_.device_guard().fault(), DeviceFault::imu_silent);
  cycle_.set_walking(false);  // the operator stops meanwhile: no walk when the IMU is back
  frame_.imu.stale = false;
  frame_.imu.age_cycles = 0;
  run(5);
  EXPECT_FALSE(cycle_.walking());
  EXPECT_FALSE(cycle_.device_hold());
}

TEST_F(RobotCycleFaults, HardwareErrorWaitsForTheOperatorsClear) {
  run(50);
  cycle_.set_walking(true);
  run(10);
  frame_.hardware_error_bits[9] = 0x20;  // overload
  run(1);
  EXPECT_FALSE(cycle_.walking());
  frame_.hardware_error_bits[9] = 0;
  run(50);
  EXPECT_FALSE(cycle_.walking());
  cycle_.clear_hardware_errors();
  run(2);
  EXPECT_TRUE(cycle_.walking());
}

}  // namespace
}  // namespace capstep::control
