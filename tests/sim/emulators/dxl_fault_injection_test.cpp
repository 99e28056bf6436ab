// End to end with faults: 20 servos, 1 % of status packets lost, 0.1 % of bytes corrupted and one
// servo removed. Every injected fault must show up in the bus master's counters, and no cycle may
// block past its deadline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;
using capstep::rt::kNsPerMs;
using capstep::rt::monotonic_now_ns;

TEST(DxlFaultInjection, EveryFaultCountedNothingBlocks) {
  constexpr int kServos = 20;
  constexpr std::uint8_t kRemoved = 7;
  constexpr int kCycles = 1500;
  sim::SimpleServoBackend backend(kServos);
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < kServos; ++i) {
    sim::EmulatedServoConfig e;
    e.id = static_cast<std::uint8_t>(i + 1);
    e.model_number = 321;  // MX-106(2.0): Sync Read, replies one per ID
    ecfg.push_back(e);
    dxl::ServoConfig c;
    c.id = e.id;
    c.joint_index = static_cast<std::uint32_t>(i);
    cfg.push_back(c);
  }
  sim::DxlBusEmulator emu(ecfg, backend);
  emu.start();
  drivers::SerialOptions po;
  po.warn_latency_timer = false;
  drivers::SerialPort port(emu.slave_path(), po);
  dxl::BusMasterConfig bc;
  // Far above the pty round trip, so a late reply never counts as a fault the emulator did not
  // inject; the stop-after-the-last-reply rule keeps the cycle short anyway.
  bc.reply_margin_ns = 50 * kNsPerMs;
  bc.require_all_servos = false;
  dxl::BusMaster bus(port, cfg, bc);
  bus.configure();  // fault-free configure
  emu.remove_servo(kRemoved);
  const auto before = emu.counters();
  std::vector<std::uint64_t> base(kServos);
  for (int k = 0; k < kServos; ++k)
    base[static_cast<std::size_t>(k)] = bus.states()[static_cast<std::size_t>(k)].counters.timeouts +
                                        bus.states()[static_cast<std::size_t>(k)].counters.crc_errors;
  sim::DxlFaults f;
  f.drop_status = 0.01;
  f.corrupt_byte = 0.001;
  f.seed = 42;
  emu.set_faults(f);

  ActuatorCommand cmd;
  cmd.joint_count = kServos;
  std::int64_t worst_overshoot = 0;
  int late_cycles = 0;
  for (int c = 0; c < kCycles; ++c) {
    const auto deadline = monotonic_now_ns() + 150 * kNsPerMs;
    bus.write(cmd, deadline);
    bus.read(deadline);
    const auto overshoot = monotonic_now_ns() - deadline;
    worst_overshoot = std::max(worst_overshoot, overshoot);
    if (overshoot > 2 * kNsPerMs) ++late_cycles;
  }
  emu.set_faults({});
  const auto after = emu.counters();
  const std::uint64_t injected = (after.status_dropped - before.status_dropped) +
                                 (after.status_corrupted - before.status_corrupted);
  std::uint64_t counted = 0, timeouts = 0, crc = 0, removed_misses = 0;
  for (int k = 0; k < kServos; ++k) {
    const auto& s = bus.states()[static_cast<std::size_t>(k)];
    const std::uint64_t faults = s.counters.timeouts + s.counters.crc_errors - base[static_cast<std::size_t>(k)];
    if (cfg[static_cast<std::size_t>(k)].id == kRemoved) {
      removed_misses = faults;
      continue;
    }
    counted += faults;
    timeouts += s.counters.timeouts;
    crc += s.counters.crc_errors;
  }
  std::printf("cycles %d: injected %llu (dropped %llu, corrupted packets %llu, bytes %llu); "
              "counted %llu (timeouts %llu, crc %llu); removed servo misses %llu; parser crc %llu "
              "garbage %llu; worst return after deadline %lld ns, cycles > 2 ms late %d\n",
              kCycles, static_cast<unsigned long long>(injected),
              static_cast<unsigned long long>(after.status_dropped - before.status_dropped),
              static_cast<unsigned long long>(after.status_corrupted - before.status_corrupted),
              static_cast<unsigned long long>(after.bytes_corrupted - before.bytes_corrupted),
              static_cast<unsigned long long>(counted), static_cast<unsigned long long>(timeouts),
              static_cast<unsigned long long>(crc), static_cast<unsigned long long>(removed_misses),
              static_cast<unsigned long long>(bus.parser_counters().crc_errors),
              static_cast<unsigned long long>(bus.parser_counters().garbage_bytes),
              static_cast<long long>(worst_overshoot), late_cycles);
  EXPECT_GT(after.status_dropped - before.status_dropped, 100u);  // ~1 % of ~30000 packets
  EXPECT_GT(after.status_corrupted - before.status_corrupted, 100u);
  // Every injected fault is counted. On a quiet machine the counts are equal; on a heavily
  // loaded one the emulator thread can be descheduled past the 50 ms margin, which the master
  // rightly counts as a timeout too: allow that, bounded.
  EXPECT_GE(counted, injected);
  EXPECT_LE(counted, injected + kCycles / 100);
  EXPECT_GE(removed_misses, static_cast<std::uint64_t>(kCycles));
  // The waits are bounded by the deadline; a return later than that is the scheduler
  // preempting the test process, which must stay rare.
  EXPECT_LE(late_cycles, kCycles / 100);
  SensorFrame frame;
  bus.fill(frame);
  EXPECT_EQ(frame.status[kRemoved - 1], JointStatus::missing);
}
