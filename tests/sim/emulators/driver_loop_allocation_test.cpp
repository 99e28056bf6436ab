// The drivers' loop functions allocate nothing: RobotHardware::read/write (bus master + CAN IMU)
// over many cycles against the emulators, including the fault paths (lost and corrupted status
// packets, a removed servo, Fast Sync Read fallback, bus-off), counted with rt::AllocationScope.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <vector>

#include "drivers/can/imu_can.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "drivers/robot_hardware.hpp"
#include "drivers/serial_port.hpp"
#include "rt/allocation_counter.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/can_imu_emulator.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;

namespace {
void run_without_allocating(std::uint16_t model) {
  ASSERT_TRUE(rt::allocation_counting_active());
  constexpr int kN = 12;
  sim::SimpleServoBackend backend(kN);
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < kN; ++i) {
    sim::EmulatedServoConfig e;
    e.id = static_cast<std::uint8_t>(i + 1);
    e.model_number = model;
    ecfg.push_back(e);
    dxl::ServoConfig c;
    c.id = e.id;
    c.joint_index = static_cast<std::uint32_t>(i);
    c.nominal_p_gain = 800;
    cfg.push_back(c);
  }
  sim::DxlBusEmulator emu(ecfg, backend);
  // Both ends traced, as `capstep run --hw hil --io-trace` does: recording must not allocate.
  sim::InstructionTraceRing emu_trace(64);
  emu.set_trace(&emu_trace);
  emu.start();
  drivers::SerialOptions so;
  so.warn_latency_timer = false;
  drivers::SerialPort port(emu.slave_path(), so);
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 10 * rt::kNsPerMs;
  dxl::BusMaster bus(port, cfg, bc);
  dxl::ReadTraceRing bus_trace(64);  // smaller than the cycles: the ring wraps in the loop
  bus.set_trace(&bus_trace);
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds), 0);
  sim::ConstantImuBackend imu_backend;
  sim::CanImuEmulator imu_emu(imu_backend, fds[1]);
  can::ImuCan imu(can::CanSocket::adopt(fds[0]));
  drivers::RobotHardware hw(bus, &imu);
  hw.configure();
  hw.activate();
  emu.set_hardware_error(3, 0x20);
  sim::DxlFaults f;
  f.drop_status = 0.02;
  f.corrupt_byte = 0.002;
  emu.set_faults(f);
  emu.remove_servo(kN);  // the last one: the longest wait, and the Fast read fallback
  SensorFrame frame;
  ActuatorCommand cmd;
  cmd.joint_count = kN;
  cmd.torque_enable = true;
  cmd.use_goal_current = true;
  rt::AllocationScope scope;
  for (int c = 0; c < 150; ++c) {
    imu_emu.send_sample();
    if (c == 100) imu_emu.inject_bus_off();
    const auto deadline = rt::monotonic_now_ns() + 40 * rt::kNsPerMs;
    cmd.stiffness.fill(c % 2 ? 1.0 : 0.5);  // gains change every cycle
    cmd.goal_current_a.fill(0.01 * c);
    hw.write(cmd, deadline);
    hw.read(frame, deadline);
  }
  const auto allocations = scope.allocations();
  EXPECT_EQ(allocations, 0u) << "method: " << rt::allocation_counting_method();
  EXPECT_GE(bus_trace.pushed(), 150u);  // every present read recorded
  EXPECT_TRUE(frame.imu.valid);
  EXPECT_TRUE(imu.socket().state().bus_off);
  EXPECT_EQ(frame.status[kN - 1], JointStatus::missing);
  EXPECT_EQ(frame.status[2], JointStatus::hardware_error);
  hw.deactivate();
  emu.stop();
  ::close(fds[1]);
}
}  // namespace

TEST(DriverLoopAllocation, SyncReadPathAllocatesNothing) { run_without_allocating(321); }

TEST(DriverLoopAllocation, FastSyncReadPathAllocatesNothing) { run_without_allocating(1030); }
