// Dynamixel bus benchmarks.
// 1. BM_CodecCycle20: CPU time of one cycle's protocol work for 20 servos: encode the Sync Write
//    of 20 goal positions and the Sync Read instruction, then parse 20 Sync Read status packets
//    and extract current/velocity/position. Target <= 2 us.
// 2. BM_BusCycleWireTime: the real bus master + serial port against the emulator with wire time
//    modelled at the baud rate. The limit is what the wire must carry per cycle and nothing
//    else: every byte the master wrote or read at 10 bits per byte (8N1), plus the Return Delay
//    Time of every status packet the emulator sent (the emulator models exactly these; it adds
//    no inter-packet gap, so neither does the limit):
//        T_wire = 10 (tx_bytes + rx_bytes) / baud + status_packets * return_delay
//    Counters report achieved Hz, limit Hz = 1 / T_wire and their ratio (target >= 95 %).
//    Transport 0: a pty, both ends sleeping in poll(): every transaction also pays the tty's
//    flip-buffer worker and two thread wake-ups (the emulation's stand-in for USB latency).
//    Transport 1: the emulator's socketpair, the master busy-waiting around the expected end of
//    each reply (BusMasterConfig::spin_window_ns) and the emulator listening the same way, so
//    what is left is the wire and the master's own work.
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
  const bool socket = state.range(2) != 0;
  const auto return_delay_2us = static_cast<std::uint8_t>(state.range(3));
  constexpr std::int64_t kSpinNs = 200 * rt::kNsPerUs;
  constexpr int kN = 20;
  sim::SimpleServoBackend backend(kN);
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < kN; ++i) {
    sim::EmulatedServoConfig e;
    e.id = static_cast<std::uint8_t>(i + 1);
    e.model_number = 321;
    e.baud_code = static_cast<std::uint8_t>(dxl::baud_code(baud));
    e.return_delay_2us = return_delay_2us;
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
  if (socket) {
    eo.transport = sim::DxlTransport::socket;
    eo.listen_spin_ns = kSpinNs;
  }
  sim::DxlBusEmulator emu(ecfg, backend, eo);
  // Both ends under SCHED_FIFO when permitted, so other processes do not stretch the cycle.
  sched_param sp{};
  sp.sched_priority = 79;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  emu.start();
  drivers::SerialOptions so;
  so.baud = baud;
  so.warn_latency_timer = false;
  drivers::SerialPort port = socket ? drivers::SerialPort::adopt(emu.take_client_fd(), baud,
                                                                 emu.slave_path())
                                     : drivers::SerialPort(emu.slave_path(), so);
  dxl::BusMasterConfig bc;
  bc.reply_margin_ns = 5 * rt::kNsPerMs;
  bc.slow_period_cycles = slow_period;
  bc.return_delay_ns = 2000 * return_delay_2us;
  if (socket) bc.spin_window_ns = kSpinNs;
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
  const auto e0 = emu.counters();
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
  const auto e1 = emu.counters();
  std::uint64_t faults1 = 0;
  for (const auto& s : bus.states()) faults1 += s.counters.timeouts + s.counters.crc_errors;
  const double bytes = static_cast<double>((c1.tx_bytes - c0.tx_bytes) + (c1.rx_bytes - c0.rx_bytes));
  const double statuses = static_cast<double>(e1.status_sent - e0.status_sent);
  const double wire_s = bytes * 10.0 / baud + statuses * 2e-6 * return_delay_2us;
  const double wire_s_per_cycle = wire_s / static_cast<double>(cycles);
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
// Args: baud, slow item every N cycles (1: every cycle; 10: voltage/temperature at a tenth),
// transport (0: pty, sleeping waits; 1: socket, spinning waits), Return Delay Time (x 2 us).
BENCHMARK(BM_BusCycleWireTime)
    ->ArgNames({"baud", "slow", "socket", "rdt2us"})
    ->Args({1'000'000, 1, 0, 0})
    ->Args({1'000'000, 10, 0, 0})
    ->Args({3'000'000, 1, 0, 0})
    ->Args({1'000'000, 1, 1, 0})
    ->Args({1'000'000, 10, 1, 0})
    ->Args({3'000'000, 1, 1, 0})
    ->Args({3'000'000, 10, 1, 0})
    ->Args({4'000'000, 1, 1, 0})
    ->Args({1'000'000, 1, 1, 25})
    ->Iterations(400)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
