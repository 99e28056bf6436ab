// Several servo buses read at once (drivers::RobotHardware over dxl::BusMaster's split-phase
// read): against three emulated buses that model their wire time at 1 Mbit/s, one cycle's present
// read of all three takes about as long as one bus's, not three times as long; a silent servo on one
// bus costs that bus its timeout, not the others their replies; the read never passes its
// deadline; and it allocates nothing, faults included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/robot_hardware.hpp"
#include "drivers/serial_port.hpp"
#include "rt/allocation_counter.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;

namespace {

constexpr int kBuses = 3;
constexpr int kServos = 8;  // per bus: 22 + 168 bytes of sync read, 1.9 ms at 1 Mbit/s
constexpr std::uint32_t kBaud = 1'000'000;

struct Buses {
  std::vector<std::unique_ptr<sim::SimpleServoBackend>> backends;
  std::vector<std::unique_ptr<sim::DxlBusEmulator>> emulators;
  std::vector<std::unique_ptr<drivers::SerialPort>> ports;
  std::vector<std::unique_ptr<dxl::BusMaster>> masters;
  std::vector<dxl::BusMaster*> list;

  Buses() {
    for (int b = 0; b < kBuses; ++b) {
      std::vector<sim::EmulatedServoConfig> ecfg;
      std::vector<dxl::ServoConfig> cfg;
      for (int i = 0; i < kServos; ++i) {
        sim::EmulatedServoConfig e;
        e.id = static_cast<std::uint8_t>(10 * b + i + 1);
        e.model_number = 321;  // MX-106(2.0): plain Sync Read
        ecfg.push_back(e);
        dxl::ServoConfig c;
        c.id = e.id;
        c.joint_index = static_cast<std::uint32_t>(kServos * b + i);
        cfg.push_back(c);
      }
      backends.push_back(std::make_unique<sim::SimpleServoBackend>(kServos));
      sim::DxlBusEmulatorOptions eo;
      eo.transport = sim::DxlTransport::socket;
      eo.model_wire_time = true;
      eo.baud = kBaud;
      eo.rt_priority = 70;  // the devices answer on time on a busy machine (ignored if not allowed)
      emulators.push_back(std::make_unique<sim::DxlBusEmulator>(ecfg, *backends.back(), eo));
      emulators.back()->start();
      ports.push_back(std::make_unique<drivers::SerialPort>(drivers::SerialPort::adopt(
          emulators.back()->take_client_fd(), kBaud, "bus " + std::to_string(b))));
      dxl::BusMasterConfig bc;
      bc.reply_margin_ns = 10 * rt::kNsPerMs;  // a busy host's late reply is not a lost one
      bc.slow_period_cycles = 1'000'000;       // the present reads alone: the part read at once
      masters.push_back(std::make_unique<dxl::BusMaster>(*ports.back(), cfg, bc));
      list.push_back(masters.back().get());
    }
  }
  ~Buses() {
    for (auto& e : emulators) e->stop();
  }
};

/// Median duration (ns) of `reads` calls of `read`.
template <typename Read>
std::int64_t median_ns(int reads, Read read) {
  std::vector<std::int64_t> d;
  for (int i = 0; i < reads; ++i) {
    const std::int64_t t0 = rt::monotonic_now_ns();
    read(t0 + 50 * rt::kNsPerMs);
    d.push_back(rt::monotonic_now_ns() - t0);
  }
  std::sort(d.begin(), d.end());
  return d[d.size() / 2];
}

TEST(RobotHardwareBuses, ThreeBusesReadInAboutTheTimeOfOne) {
  Buses buses;
  drivers::RobotHardware hw(buses.list, nullptr);
  hw.configure();
  SensorFrame frame;
  const std::int64_t one = median_ns(15, [&](std::int64_t d) { buses.list[0]->read(d); });
  const std::int64_t all = median_ns(15, [&](std::int64_t d) { hw.read(frame, d); });
  EXPECT_GT(one, 1'500'000) << "the emulator models the wire time";
  std::printf("present read: one bus %.2f ms, three buses at once %.2f ms\n", one * 1e-6, all * 1e-6);
  // One after the other would take three times as long.
  EXPECT_LT(all, one * 2) << "one bus " << one << " ns, three buses " << all << " ns";
  EXPECT_EQ(frame.joint_count, static_cast<std::uint32_t>(kBuses * kServos));
  for (int j = 0; j < kBuses * kServos; ++j) EXPECT_EQ(frame.status[j], JointStatus::ok) << j;
}

TEST(RobotHardwareBuses, ASilentServoCostsOnlyItsBus) {
  Buses buses;
  drivers::RobotHardware hw(buses.list, nullptr);
  hw.configure();
  buses.emulators[1]->remove_servo(14);  // bus 1, the 4th of 8: the rest of bus 1 still answers
  SensorFrame frame;
  rt::AllocationScope scope;
  for (int c = 0; c < 60; ++c) hw.read(frame, rt::monotonic_now_ns() + 20 * rt::kNsPerMs);
  EXPECT_EQ(scope.allocations(), 0u) << "method: " << rt::allocation_counting_method();
  for (int j = 0; j < kBuses * kServos; ++j)
    EXPECT_EQ(frame.status[j], j == kServos + 3 ? JointStatus::missing : JointStatus::ok) << j;
  EXPECT_GE(buses.masters[1]->states()[3].counters.timeouts, 60u);
  EXPECT_EQ(buses.masters[0]->states()[3].counters.timeouts, 0u);
  EXPECT_EQ(buses.masters[2]->states()[3].counters.timeouts, 0u);
}

TEST(RobotHardwareBuses, TheReadEndsByItsDeadline) {
  Buses buses;
  drivers::RobotHardware hw(buses.list, nullptr);
  hw.configure();
  SensorFrame frame;
  std::vector<std::int64_t> late;
  for (int c = 0; c < 21; ++c) {
    const std::int64_t deadline = rt::monotonic_now_ns() + 1 * rt::kNsPerMs;  // < 1.9 ms of wire
    hw.read(frame, deadline);
    late.push_back(rt::monotonic_now_ns() - deadline);
  }
  std::sort(late.begin(), late.end());
  // Waiting for the replies would end ~0.9 ms late every time; a busy host is late now and then.
  EXPECT_LT(late[late.size() / 2], 300 * rt::kNsPerUs) << "median past the deadline";
  EXPECT_LT(late.back(), 5 * rt::kNsPerMs) << "worst past the deadline";
  std::uint64_t hits = 0;
  for (const auto* m : buses.list) hits += m->counters().deadline_hits;
  EXPECT_GT(hits, 0u) << "reads were cut by the deadline";
}

}  // namespace
