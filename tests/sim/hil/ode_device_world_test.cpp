// The shipped robot's ODE world behind the Dynamixel bus emulator, driven through the real bus
// master: every servo (two-servo joints included) reads its own joint and drives it, and the
// robot stands on the standing pose sent over the bus.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"
#include "sim/hil/ode_device_world.hpp"
#include "tests/sim/robot_fixture.hpp"

using namespace capstep;
using capstep::rt::kNsPerMs;

TEST(OdeDeviceWorld, StandsOnTheStandingPoseSentOverTheBus) {
  const control::RobotModel& model = sim::testing::shipped_model();
  sim::OdeDeviceWorld world(model, sim::testing::shipped_sim_config());
  auto servos = world.emulated_servos();
  bool two_servo_joint = false;
  for (std::size_t j = 0; j < model.dof(); ++j) two_servo_joint |= model.joint(j).servo.count > 1;
  ASSERT_TRUE(two_servo_joint);  // the case that needs the list order kept
  for (auto& e : servos) e.baud_code = static_cast<std::uint8_t>(dxl::baud_code(4'000'000));
  sim::DxlBusEmulatorOptions eo;
  eo.baud = 4'000'000;
  eo.transport = sim::DxlTransport::socket;
  sim::DxlBusEmulator emu(servos, world, eo);
  world.start();
  emu.start();
  drivers::SerialPort port = drivers::SerialPort::adopt(emu.take_client_fd(), eo.baud, "world");
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 20 * kNsPerMs;  // a loaded CI machine must not turn delays into timeouts
  dxl::BusMaster bus(port, world.servo_configs(), bc);
  bus.configure();
  ActuatorCommand cmd;
  cmd.joint_count = static_cast<std::uint32_t>(model.dof());
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < model.dof(); ++j) {
    cmd.q_goal_rad[j] = model.standing_pose()[j];
    cmd.stiffness[j] = 1.0;
  }
  // 1.5 s at 250 Hz: long enough for a mis-driven joint to topple the robot (it did in ~1 s).
  std::int64_t next = rt::monotonic_now_ns();
  for (int k = 0; k < 375; ++k) {
    next += 4 * kNsPerMs;
    bus.write(cmd, next);
    bus.read(next);
    rt::sleep_until_ns(next);
  }
  bus.read(rt::monotonic_now_ns() + 50 * kNsPerMs);
  SensorFrame frame;
  bus.fill(frame);
  EXPECT_EQ(world.falls(), 0u);
  EXPECT_LT(world.ground_truth().trunk_tilt_rad, 0.05);
  for (std::size_t j = 0; j < model.dof(); ++j) {
    EXPECT_NEAR(frame.q_rad[j], cmd.q_goal_rad[j], 0.05) << model.joint(j).name;
    // The driver's nominal P gain is the simulated servo's own: stiffness 1 is that servo.
    EXPECT_DOUBLE_EQ(world.stiffness(j), 1.0) << model.joint(j).name;
  }
  // Compliance through the driver: stiffness 0.5 becomes Position P Gain 0.5 P on the bus, and
  // the simulated servo behind it runs at half its gain.
  const std::size_t last = model.dof() - 1;
  cmd.stiffness[last] = 0.5;
  for (int k = 0; k < 10; ++k) {
    next = rt::monotonic_now_ns() + 4 * kNsPerMs;
    bus.write(cmd, next);
    bus.read(next);
    rt::sleep_until_ns(next);
  }
  const double p_nominal = world.servo_configs()[0].nominal_p_gain;
  EXPECT_GT(p_nominal, 0.0);
  EXPECT_NEAR(world.stiffness(last), 0.5, 1.0 / p_nominal) << model.joint(last).name;
  EXPECT_DOUBLE_EQ(world.stiffness(0), 1.0);
  emu.stop();
  world.stop();
}
