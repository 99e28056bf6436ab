// The bus master over the emulator's socket transport, with wire time modelled: every reply
// arrives, and no cycle is ever shorter than what the wire must carry (the emulator never
// delivers a byte before its modelled wire time, with the spinning waits on both ends).
#include <gtest/gtest.h>

#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;
using capstep::rt::kNsPerMs;
using capstep::rt::kNsPerUs;
using capstep::rt::monotonic_now_ns;

TEST(DxlSocketTransport, CyclesNeverBeatTheWireAndLoseNothing) {
  constexpr int kN = 6;
  constexpr std::uint32_t kBaud = 1'000'000;
  constexpr std::uint8_t kReturnDelay2us = 5;  // 10 us per status packet
  sim::SimpleServoBackend backend(kN);
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < kN; ++i) {
    sim::EmulatedServoConfig e;
    e.id = static_cast<std::uint8_t>(i + 1);
    e.model_number = 321;  // MX-106(2.0): Sync Read
    e.return_delay_2us = kReturnDelay2us;
    ecfg.push_back(e);
    dxl::ServoConfig c;
    c.id = e.id;
    c.joint_index = static_cast<std::uint32_t>(i);
    cfg.push_back(c);
  }
  sim::DxlBusEmulatorOptions eo;
  eo.model_wire_time = true;
  eo.baud = kBaud;
  eo.transport = sim::DxlTransport::socket;
  eo.listen_spin_ns = 100 * kNsPerUs;
  sim::DxlBusEmulator emu(ecfg, backend, eo);
  EXPECT_EQ(emu.slave_path(), "socketpair");
  const int fd = emu.take_client_fd();
  ASSERT_GE(fd, 0);
  EXPECT_EQ(emu.take_client_fd(), -1);  // handed over once
  emu.start();
  drivers::SerialPort port = drivers::SerialPort::adopt(fd, kBaud, emu.slave_path());
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 20 * kNsPerMs;  // a loaded CI machine must not turn delays into timeouts
  bc.return_delay_ns = 2000 * kReturnDelay2us;
  bc.spin_window_ns = 100 * kNsPerUs;
  dxl::BusMaster bus(port, cfg, bc);
  bus.configure();
  ActuatorCommand cmd;
  cmd.joint_count = kN;
  constexpr int kCycles = 30;
  for (int c = 0; c < kCycles; ++c) {
    const auto b0 = bus.counters();
    const auto s0 = emu.counters().status_sent;
    const auto t0 = monotonic_now_ns();
    ASSERT_TRUE(bus.write(cmd, t0 + 100 * kNsPerMs));
    ASSERT_TRUE(bus.read(t0 + 100 * kNsPerMs));
    const auto took = monotonic_now_ns() - t0;
    const auto b1 = bus.counters();
    const auto statuses = emu.counters().status_sent - s0;
    const auto bytes = (b1.tx_bytes - b0.tx_bytes) + (b1.rx_bytes - b0.rx_bytes);
    const auto wire_ns = static_cast<std::int64_t>(bytes) * 10 * rt::kNsPerSec / kBaud +
                         static_cast<std::int64_t>(statuses) * 2000 * kReturnDelay2us;
    EXPECT_EQ(statuses, static_cast<std::uint64_t>(kN + 1)) << c;  // sync read + slow item
    EXPECT_GE(took, wire_ns) << "cycle " << c << " beat the wire";
  }
  for (const auto& s : bus.states()) {
    EXPECT_EQ(s.counters.timeouts, 0u);
    EXPECT_EQ(s.counters.crc_errors, 0u);
  }
}
