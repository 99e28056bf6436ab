// Lock-free channel costs: SPSC ring ping-pong round trip between two threads (rigtorp's
// measure), single-thread push+pop, and mailbox write/read of a SensorFrame (~2 KB), alone and
// while another thread writes continuously.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "drivers/hardware_interface.hpp"
#include "rt/mailbox.hpp"
#include "rt/spsc_ring.hpp"

namespace {

using capstep::SensorFrame;
using capstep::rt::Mailbox;
using capstep::rt::SpscRing;

// One round trip: main pushes to `ping`, the echo thread pops it and pushes it back on `pong`.
void BM_SpscRingRoundTrip(benchmark::State& state) {
  SpscRing<std::uint64_t> ping(1024);
  SpscRing<std::uint64_t> pong(1024);
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    std::uint64_t v = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      if (ping.try_pop(v)) {
        while (!pong.try_push(v)) {
        }
      }
    }
  });
  std::uint64_t n = 0;
  {  // one round trip first, so the echo thread is known to run
    std::uint64_t back = 0;
    while (!ping.try_push(n)) {
    }
    while (!pong.try_pop(back)) std::this_thread::yield();
  }
  for (auto _ : state) {
    while (!ping.try_push(n)) {
    }
    std::uint64_t back = 0;
    while (!pong.try_pop(back)) {
    }
    benchmark::DoNotOptimize(back);
    ++n;
  }
  stop.store(true);
  echo.join();
}
BENCHMARK(BM_SpscRingRoundTrip)->UseRealTime();

void BM_SpscRingPushPopSameThread(benchmark::State& state) {
  SpscRing<std::uint64_t> ring(1024);
  std::uint64_t v = 0;
  for (auto _ : state) {
    ring.try_push(v);
    ring.try_pop(v);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_SpscRingPushPopSameThread);

void BM_MailboxWriteSensorFrame(benchmark::State& state) {
  Mailbox<SensorFrame> box;
  SensorFrame frame;
  for (auto _ : state) {
    ++frame.stamp_ns;
    box.write(frame);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * sizeof(SensorFrame)));
}
BENCHMARK(BM_MailboxWriteSensorFrame);

void BM_MailboxReadSensorFrame(benchmark::State& state) {
  Mailbox<SensorFrame> box;
  SensorFrame frame;
  box.write(frame);
  for (auto _ : state) {
    benchmark::DoNotOptimize(box.try_read(frame));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * sizeof(SensorFrame)));
}
BENCHMARK(BM_MailboxReadSensorFrame);

// Reader cost while a writer thread publishes back to back (retries included; a failed bounded
// try counts as an iteration too and is reported as failed_reads).
void BM_MailboxReadSensorFrameContended(benchmark::State& state) {
  Mailbox<SensorFrame> box;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    SensorFrame w;
    while (!stop.load(std::memory_order_relaxed)) {
      ++w.stamp_ns;
      box.write(w);
    }
  });
  while (box.version() == 0) std::this_thread::yield();  // the writer is running
  SensorFrame frame;
  std::int64_t failed = 0;
  for (auto _ : state) {
    if (box.try_read(frame) == 0) ++failed;
    benchmark::ClobberMemory();
  }
  stop.store(true);
  writer.join();
  state.counters["failed_read_fraction"] =
      benchmark::Counter(static_cast<double>(failed), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MailboxReadSensorFrameContended)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
