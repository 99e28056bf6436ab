// End to end: the real bus master and serial port against the Dynamixel bus emulator on a pty.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/packet.hpp"
#include "drivers/dxl/packet_parser.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;
using capstep::rt::kNsPerMs;
using capstep::rt::monotonic_now_ns;

namespace {
std::vector<sim::EmulatedServoConfig> servo_configs(int n, std::uint16_t model) {
  std::vector<sim::EmulatedServoConfig> v;
  for (int i = 0; i < n; ++i) {
    sim::EmulatedServoConfig c;
    c.id = static_cast<std::uint8_t>(i + 1);
    c.model_number = model;
    v.push_back(c);
  }
  return v;
}

std::vector<dxl::ServoConfig> bus_configs(int n) {
  std::vector<dxl::ServoConfig> v;
  for (int i = 0; i < n; ++i) {
    dxl::ServoConfig c;
    c.id = static_cast<std::uint8_t>(i + 1);
    c.joint_index = static_cast<std::uint32_t>(n - 1 - i);  // reversed, to test the mapping
    c.direction = (i % 2) ? -1 : 1;
    c.zero_offset_rad = 0.1 * i;
    v.push_back(c);
  }
  return v;
}

/// Generous reply margin: a loaded CI machine must not turn scheduling delays into timeouts.
dxl::BusMasterConfig relaxed() {
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 20 * kNsPerMs;
  return bc;
}

drivers::SerialOptions port_options() {
  drivers::SerialOptions o;
  o.baud = 1'000'000;
  o.warn_latency_timer = false;
  return o;
}

/// Sends one instruction and returns the first status reply (raw test client).
bool transact(drivers::SerialPort& port, const std::uint8_t* tx, std::size_t n, dxl::Packet& out,
              dxl::PacketParser& parser) {
  parser.reset();
  port.flush_input();
  if (!port.write_all(tx, n, monotonic_now_ns() + 100 * kNsPerMs)) return false;
  std::uint8_t rx[256];
  const auto until = monotonic_now_ns() + 100 * kNsPerMs;
  while (monotonic_now_ns() < until) {
    const long r = port.read_some(rx, sizeof rx, until);
    if (r <= 0) return false;
    parser.feed(rx, static_cast<std::size_t>(r));
    if (parser.next(out)) return true;
  }
  return false;
}
}  // namespace

TEST(DxlBusEmulator, ReadsMapJointsAndWritesGoals) {
  sim::SimpleServoBackend backend(4);
  for (int i = 0; i < 4; ++i) {
    backend.set_position(static_cast<std::size_t>(i), 0.25 * (i + 1));
    backend.set_velocity(static_cast<std::size_t>(i), 1.0);
    backend.set_current(static_cast<std::size_t>(i), 0.5);
  }
  sim::DxlBusEmulator emu(servo_configs(4, 311), backend);  // MX-64(2.0): plain Sync Read
  emu.start();
  drivers::SerialPort port(emu.slave_path(), port_options());
  const auto cfg = bus_configs(4);
  dxl::BusMaster bus(port, cfg, relaxed());
  bus.configure();
  EXPECT_FALSE(bus.using_fast_read());
  ASSERT_TRUE(bus.read(monotonic_now_ns() + 50 * kNsPerMs));
  SensorFrame frame;
  bus.fill(frame);
  EXPECT_EQ(frame.joint_count, 4u);
  for (int i = 0; i < 4; ++i) {
    const auto j = cfg[static_cast<std::size_t>(i)].joint_index;
    const double dir = cfg[static_cast<std::size_t>(i)].direction;
    // Ticks quantise to 2 pi / 4096.
    EXPECT_NEAR(frame.q_rad[j], dir * 0.25 * (i + 1) + 0.1 * i, 2e-3) << i;
    EXPECT_NEAR(frame.dq_rad_s[j], dir * 1.0, 0.03) << i;
    EXPECT_NEAR(frame.current_a[j], dir * 0.5, 4e-3) << i;
    EXPECT_EQ(frame.status[j], JointStatus::ok);
  }
  // Voltage and temperature arrive on the round robin, one servo per cycle.
  for (int c = 0; c < 4; ++c) bus.read(monotonic_now_ns() + 50 * kNsPerMs);
  bus.fill(frame);
  EXPECT_NEAR(frame.voltage_v[0], 12.0, 1e-9);
  EXPECT_NEAR(frame.temperature_c[3], 35.0, 1e-9);

  ActuatorCommand cmd;
  cmd.joint_count = 4;
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < 4; ++j) cmd.q_goal_rad[j] = 0.2 * static_cast<double>(j) - 0.3;
  ASSERT_TRUE(bus.write(cmd, monotonic_now_ns() + 50 * kNsPerMs));
  bus.read(monotonic_now_ns() + 50 * kNsPerMs);  // a read after the write: the bus has settled
  for (int i = 0; i < 4; ++i) {
    const auto& c = cfg[static_cast<std::size_t>(i)];
    const double servo_rad = c.direction * (cmd.q_goal_rad[c.joint_index] - c.zero_offset_rad);
    EXPECT_TRUE(backend.torque(static_cast<std::size_t>(i)));
    EXPECT_NEAR(backend.goal(static_cast<std::size_t>(i)), servo_rad, 2e-3) << i;
  }
}

TEST(DxlBusEmulator, MissingServoDoesNotStopTheOthers) {
  sim::SimpleServoBackend backend(5);
  sim::DxlBusEmulator emu(servo_configs(5, 311), backend);
  emu.start();
  drivers::SerialPort port(emu.slave_path(), port_options());
  auto cfg = bus_configs(5);
  dxl::BusMasterConfig bc;
  bc.require_all_servos = false;
  bc.missing_after_cycles = 5;
  bc.reply_margin_ns = 20 * kNsPerMs;  // generous: a loaded CI machine must not cause timeouts
  emu.remove_servo(3);
  dxl::BusMaster bus(port, cfg, bc);
  bus.configure();
  int late = 0;
  for (int c = 0; c < 20; ++c) {
    const auto t0 = monotonic_now_ns();
    const auto deadline = t0 + 50 * kNsPerMs;
    bus.read(deadline);
    if (monotonic_now_ns() > deadline + 2 * kNsPerMs) ++late;  // only a preempted process
  }
  EXPECT_LE(late, 1);
  SensorFrame frame;
  bus.fill(frame);
  const auto states = bus.states();
  for (std::size_t k = 0; k < 5; ++k) {
    const auto j = cfg[k].joint_index;
    if (cfg[k].id == 3) {
      EXPECT_EQ(frame.status[j], JointStatus::missing);
      EXPECT_GE(states[k].counters.timeouts, 20u);
      EXPECT_GE(frame.age_cycles[j], 20u);
    } else {
      EXPECT_EQ(frame.status[j], JointStatus::ok) << int(cfg[k].id);
      EXPECT_EQ(states[k].counters.timeouts, 0u) << int(cfg[k].id);
      EXPECT_GE(states[k].counters.reads_ok, 20u);
    }
  }
  // Configure insists on every servo unless told otherwise, naming the missing one.
  dxl::BusMaster strict(port, cfg, relaxed());
  try {
    strict.configure();
    FAIL() << "configure() accepted a missing servo";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("servo ID(s) 3 did not answer"), std::string::npos)
        << e.what();
  }
}

TEST(DxlBusEmulator, AlertBitTriggersHardwareErrorRead) {
  sim::SimpleServoBackend backend(3);
  sim::DxlBusEmulator emu(servo_configs(3, 311), backend);
  emu.start();
  drivers::SerialPort port(emu.slave_path(), port_options());
  const auto cfg = bus_configs(3);
  dxl::BusMaster bus(port, cfg, relaxed());
  bus.configure();
  emu.set_hardware_error(2, 0x04);  // overheating
  for (int c = 0; c < 3; ++c) bus.read(monotonic_now_ns() + 50 * kNsPerMs);
  const auto& s = bus.states()[1];
  EXPECT_TRUE(s.alert);
  EXPECT_EQ(s.hardware_error, 0x04);
  EXPECT_GE(s.counters.alerts, 1u);
  EXPECT_EQ(s.counters.hardware_error_reads, 1u);
  SensorFrame frame;
  bus.fill(frame);
  EXPECT_EQ(frame.status[cfg[1].joint_index], JointStatus::hardware_error);
  EXPECT_EQ(frame.hardware_error_bits[cfg[1].joint_index], 0x04);
}

TEST(DxlBusEmulator, FastSyncReadAndFallbackWhenAServoGoes) {
  sim::SimpleServoBackend backend(4);
  backend.set_position(2, -0.5);
  sim::DxlBusEmulator emu(servo_configs(4, 1030), backend);  // XM430: Fast Sync Read
  emu.start();
  drivers::SerialPort port(emu.slave_path(), port_options());
  const auto cfg = bus_configs(4);
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 20 * kNsPerMs;
  dxl::BusMaster bus(port, cfg, bc);
  bus.configure();
  ASSERT_TRUE(bus.using_fast_read());
  ASSERT_TRUE(bus.read(monotonic_now_ns() + 50 * kNsPerMs));
  SensorFrame frame;
  bus.fill(frame);
  EXPECT_NEAR(frame.q_rad[cfg[2].joint_index], -0.5 + 0.2, 2e-3);
  EXPECT_EQ(bus.counters().fast_read_failures, 0u);
  emu.remove_servo(4);
  for (int c = 0; c < 12; ++c) bus.read(monotonic_now_ns() + 20 * kNsPerMs);
  EXPECT_FALSE(bus.using_fast_read());
  EXPECT_EQ(bus.counters().fast_read_fallbacks, 1u);
  bus.read(monotonic_now_ns() + 20 * kNsPerMs);
  EXPECT_TRUE(bus.states()[0].fresh);
  EXPECT_FALSE(bus.states()[3].fresh);
}

TEST(DxlBusEmulator, ServoRulesTorqueLockAndStatusReturnLevel) {
  sim::SimpleServoBackend backend(1);
  sim::DxlBusEmulator emu(servo_configs(1, 1030), backend);
  emu.start();
  drivers::SerialPort port(emu.slave_path(), port_options());
  dxl::PacketParser parser;
  dxl::Packet st;
  std::uint8_t tx[64];
  const std::uint8_t on[] = {1};
  ASSERT_TRUE(transact(port, tx, dxl::encode_write(tx, 1, 64, on), st, parser));
  EXPECT_EQ(st.error_number(), 0);
  const std::uint8_t rdt[] = {0};
  ASSERT_TRUE(transact(port, tx, dxl::encode_write(tx, 1, 9, rdt), st, parser));
  EXPECT_EQ(st.error_number(), 7);  // EEPROM locked while torque is on: Access error
  ASSERT_TRUE(transact(port, tx, dxl::encode_write(tx, 1, 132, on), st, parser));
  EXPECT_EQ(st.error_number(), 7);  // read-only item
  ASSERT_TRUE(transact(port, tx, dxl::encode_read(tx, 1, 250, 10), st, parser));
  EXPECT_EQ(st.error_number(), 4);  // beyond the table: Data Range
  const std::uint8_t level1[] = {1};
  ASSERT_TRUE(transact(port, tx, dxl::encode_write(tx, 1, 68, level1), st, parser));
  // Level 1: writes are no longer answered, reads and pings are.
  EXPECT_FALSE(transact(port, tx, dxl::encode_write(tx, 1, 65, on), st, parser));
  ASSERT_TRUE(transact(port, tx, dxl::encode_read(tx, 1, 65, 1), st, parser));
  EXPECT_EQ(st.data[0], 1);
  ASSERT_TRUE(transact(port, tx, dxl::encode_ping(tx, 1), st, parser));
  EXPECT_EQ(dxl::get_u16(st.data), 1030);
}

TEST(DxlBusEmulator, BackendIndexFollowsTheListNotTheIdOrder) {
  // A robot lists its servos in joint order: a joint's second servo (ID 21) comes before ID 2.
  sim::SimpleServoBackend backend(3);
  const std::uint8_t ids[3] = {1, 21, 2};
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < 3; ++i) {
    backend.set_position(static_cast<std::size_t>(i), 0.3 * (i + 1));
    sim::EmulatedServoConfig e;
    e.id = ids[i];
    e.model_number = 311;
    ecfg.push_back(e);
    dxl::ServoConfig c;
    c.id = ids[i];
    c.joint_index = static_cast<std::uint32_t>(i);
    cfg.push_back(c);
  }
  sim::DxlBusEmulator emu(ecfg, backend);
  emu.start();
  drivers::SerialPort port(emu.slave_path(), port_options());
  dxl::BusMaster bus(port, cfg, relaxed());
  bus.configure();
  ASSERT_TRUE(bus.read(monotonic_now_ns() + 50 * kNsPerMs));
  SensorFrame frame;
  bus.fill(frame);
  ActuatorCommand cmd;
  cmd.joint_count = 3;
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(frame.q_rad[j], 0.3 * static_cast<double>(j + 1), 2e-3) << "servo ID " << +ids[j];
    cmd.q_goal_rad[j] = -0.2 * static_cast<double>(j + 1);
  }
  ASSERT_TRUE(bus.write(cmd, monotonic_now_ns() + 50 * kNsPerMs));
  bus.read(monotonic_now_ns() + 50 * kNsPerMs);  // the bus has settled
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(backend.goal(j), cmd.q_goal_rad[j], 2e-3) << j;
}
