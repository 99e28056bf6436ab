// Dynamixel bus benchmarks.
// 1. BM_CodecCycle20: CPU time of one cycle's protocol work for 20 servos: encode the Sync Write
//    of 20 goal positions and the Sync Read instruction, then parse 20 Sync Read status packets
//    and extract current/velocity/position. Target <= 2 us.
// 2. BM_BusCycleWireTime: the real bus master + serial port against the pty emulator with wire
//    time modelled at the baud rate (return delay 0). The limit is the bytes the master actually
//    moved per cycle at 10 bits per byte; counters report achieved Hz, limit Hz and their ratio
//    (target >= 95 %). Each transaction also pays the pty's latency twice (the emulation's
//    stand-in for USB latency), so fewer transactions per cycle (slow item every 10th cycle)
//    come closer to the wire limit.
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <array>
#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/packet.hpp"
#include "drivers/dxl/packet_parser.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;

static void BM_CodecCycle20(benchmark::State& state) {
  constexpr std::size_t kN = 20;
  std::array<std::uint8_t, kN> ids{};
  for (std::size_t i = 0; i < kN; ++i) ids[i] = static_cast<std::uint8_t>(i + 1);
  // The replies as they arrive on the wire (one stream of 20 status packets).
  std::vector<std::uint8_t> stream;
  for (std::size_t i = 0; i < kN; ++i) {
    std::uint8_t data[10];
    dxl::put_u16(data, static_cast<std::uint16_t>(10 + i));
    dxl::put_u32(data + 2, static_cast<std::uint32_t>(-3));
    dxl::put_u32(data + 6, static_cast<std::uint32_t>(2048 + 17 * i));
    std::array<std::uint8_t, 64> pkt{};
    const std::size_t n = dxl::encode_status(pkt, ids[i], 0, data);
    stream.insert(stream.end(), pkt.begin(), pkt.begin() + static_cast<long>(n));
  }
  std::array<std::uint8_t, 512> tx{};
  std::array<std::uint8_t, kN * 4> goals{};
  std::array<std::int32_t, kN> position{};
  dxl::PacketParser parser;
  std::uint32_t goal = 1000;
  for (auto _ : state) {
    ++goal;
    for (std::size_t i = 0; i < kN; ++i) dxl::put_u32(goals.data() + 4 * i, goal + static_cast<std::uint32_t>(i));
    std::size_t off = dxl::encode_sync_write(tx, 116, 4, ids, goals);
    off += dxl::encode_sync_read(std::span(tx).subspan(off), 126, 10, ids);
    benchmark::DoNotOptimize(off);
    parser.reset();
    parser.feed(stream.data(), stream.size());
    dxl::Packet p;
    std::size_t got = 0;
    while (parser.next(p)) {
      position[p.id - 1u] = static_cast<std::int32_t>(dxl::get_u32(p.data + 6));
      ++got;
    }
    benchmark::DoNotOptimize(position.data());
    if (got != kN) state.SkipWithError("parse failed");
  }
  state.counters["bytes_per_cycle"] = static_cast<double>(stream.size() + 114 + 34);
}
BENCHMARK(BM_CodecCycle20);

static void BM_BusCycleWireTime(benchmark::State& state) {
  const auto baud = static_cast<std::uint32_t>(state.range(0));
  const auto slow_period = static_cast<std::uint32_t>(state.range(1));
  constexpr int kN = 20;
  sim::SimpleServoBackend backend(kN);
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < kN; ++i) {
    sim::EmulatedServoConfig e;
    e.id = static_cast<std::uint8_t>(i + 1);
    e.model_number = 321;
    e.baud_code = static_cast<std::uint8_t>(dxl::baud_code(baud));
    ecfg.push_back(e);
    dxl::ServoConfig c;
    c.id = e.id;
    c.joint_index = static_cast<std::uint32_t>(i);
    cfg.push_back(c);
  }
  sim::DxlBusEmulatorOptions eo;
  eo.model_wire_time = true;
  eo.baud = baud;
  eo.rt_priority = 80;
  sim::DxlBusEmulator emu(ecfg, backend, eo);
  // Both ends under SCHED_FIFO when permitted, so other processes do not stretch the cycle.
  sched_param sp{};
  sp.sched_priority = 79;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  emu.start();
  drivers::SerialOptions so;
  so.baud = baud;
  so.warn_latency_timer = false;
  drivers::SerialPort port(emu.slave_path(), so);
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 5 * rt::kNsPerMs;
  bc.slow_period_cycles = slow_period;
  dxl::BusMaster bus(port, cfg, bc);
  bus.configure();
  ActuatorCommand cmd;
  cmd.joint_count = kN;
  for (int w = 0; w < 20; ++w) {  // warm-up
    const auto d = rt::monotonic_now_ns() + 50 * rt::kNsPerMs;
    bus.write(cmd, d);
    bus.read(d);
  }
  const auto c0 = bus.counters();
  std::uint64_t faults0 = 0;
  for (const auto& s : bus.states()) faults0 += s.counters.timeouts + s.counters.crc_errors;
  const auto t0 = rt::monotonic_now_ns();
  std::int64_t cycles = 0;
  for (auto _ : state) {
    const auto d = rt::monotonic_now_ns() + 50 * rt::kNsPerMs;
    bus.write(cmd, d);
    bus.read(d);
    ++cycles;
  }
  const double elapsed_s = static_cast<double>(rt::monotonic_now_ns() - t0) * 1e-9;
  const auto c1 = bus.counters();
  std::uint64_t faults1 = 0;
  for (const auto& s : bus.states()) faults1 += s.counters.timeouts + s.counters.crc_errors;
  const double bytes = static_cast<double>((c1.tx_bytes - c0.tx_bytes) + (c1.rx_bytes - c0.rx_bytes));
  const double wire_s_per_cycle = bytes * 10.0 / baud / static_cast<double>(cycles);
  const double achieved_hz = static_cast<double>(cycles) / elapsed_s;
  const double limit_hz = 1.0 / wire_s_per_cycle;
  state.counters["bytes_per_cycle"] = bytes / static_cast<double>(cycles);
  state.counters["achieved_hz"] = achieved_hz;
  state.counters["limit_hz"] = limit_hz;
  state.counters["ratio"] = achieved_hz / limit_hz;
  state.counters["faults"] = static_cast<double>(faults1 - faults0);
  state.counters["fifo"] = fifo ? 1 : 0;
  emu.stop();
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
}
// Args: baud, slow item every N cycles (1: every cycle; 10: voltage/temperature at a tenth).
BENCHMARK(BM_BusCycleWireTime)
    ->Args({1'000'000, 1})
    ->Args({1'000'000, 10})
    ->Args({3'000'000, 1})
    ->Args({3'000'000, 10})
    ->Iterations(400)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
