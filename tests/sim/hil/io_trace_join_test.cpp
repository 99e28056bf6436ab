// The timeout classifier of the joined HIL I/O trace: each cause from a hand-made pair of
// records, and the join by transaction kind and number.
#include "sim/hil/io_trace_join.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "drivers/dxl/bus_master.hpp"

using namespace capstep;
using sim::TimeoutCause;

namespace {
constexpr std::int64_t kUs = 1000;

/// A present read written at 1000 us with its bound 1000 us later, one reply missed, and the
/// emulator's record of it read at once and answered at once.
sim::JoinedRead timed_out_read() {
  sim::JoinedRead j;
  j.driver.expected = 1;
  j.driver.timeouts = 1;
  j.driver.begin_ns = 990 * kUs;
  j.driver.written_ns = 1000 * kUs;
  j.driver.until_ns = 2000 * kUs;
  j.driver.timeout_ns = 1000 * kUs;
  j.driver.deadline_ns = 3000 * kUs;
  j.driver.end_ns = 2010 * kUs;
  j.matched = true;
  j.emulator.statuses = 1;
  j.emulator.woke_ns = 1010 * kUs;
  j.emulator.first_rx_ns = 1010 * kUs;
  j.emulator.last_rx_ns = 1010 * kUs;
  j.emulator.computed_ns = 1020 * kUs;
  j.emulator.first_tx_ns = 1030 * kUs;
  j.emulator.last_tx_ns = 1030 * kUs;
  return j;
}
}  // namespace

TEST(HilIoTrace, ClassifiesEachCause) {
  sim::JoinedRead ok = timed_out_read();
  ok.driver.timeouts = 0;
  EXPECT_EQ(sim::classify(ok, false), TimeoutCause::none);

  sim::JoinedRead late_loop = timed_out_read();
  late_loop.driver.end_ns = late_loop.driver.until_ns + dxl::kLateWakeNs + 1;
  EXPECT_EQ(sim::classify(late_loop, false), TimeoutCause::loop_woke_late);

  sim::JoinedRead delivery = timed_out_read();  // written in time, never read
  EXPECT_EQ(sim::classify(delivery, false), TimeoutCause::delivery_late);

  sim::JoinedRead taken_not_counted = timed_out_read();  // read after the write: not taken
  taken_not_counted.driver.last_byte_ns = 1040 * kUs;
  EXPECT_EQ(sim::classify(taken_not_counted, false), TimeoutCause::bug);

  sim::JoinedRead emu_woke = timed_out_read();
  emu_woke.emulator.first_rx_ns = emu_woke.emulator.last_rx_ns = 2500 * kUs;
  emu_woke.emulator.last_tx_ns = 2520 * kUs;
  EXPECT_EQ(sim::classify(emu_woke, false), TimeoutCause::emulator_woke_late);

  sim::JoinedRead emu_slow = timed_out_read();
  emu_slow.emulator.last_tx_ns = 2600 * kUs;
  EXPECT_EQ(sim::classify(emu_slow, false), TimeoutCause::emulator_slow);

  sim::JoinedRead cut = timed_out_read();  // the loop's deadline was the bound
  cut.driver.cut_by_deadline = 1;
  cut.driver.until_ns = cut.driver.deadline_ns = 1020 * kUs;
  cut.driver.end_ns = 1025 * kUs;
  EXPECT_EQ(sim::classify(cut, false), TimeoutCause::loop_deadline);

  sim::JoinedRead stale = timed_out_read();
  stale.driver.timeouts = 0;
  stale.driver.stale_bytes = 14;
  EXPECT_EQ(sim::classify(stale, false), TimeoutCause::bug);
  EXPECT_EQ(sim::classify(stale, true), TimeoutCause::none);  // faults injected: expected
  stale.after_timeout = true;  // the late reply of the read before, dropped: resynchronised
  EXPECT_EQ(sim::classify(stale, false), TimeoutCause::none);

  sim::JoinedRead unmatched = timed_out_read();
  unmatched.matched = false;
  EXPECT_EQ(sim::classify(unmatched, false), TimeoutCause::bug);
}

TEST(HilIoTrace, JoinsByKindAndNumberAndWritesOneRowPerRead) {
  dxl::ReadTraceRing driver(8);
  sim::InstructionTraceRing emulator(8);
  for (std::uint64_t k = 0; k < 3; ++k) {
    dxl::ReadTrace p;
    p.seq = k;
    p.written_ns = static_cast<std::int64_t>(10 + k) * kUs;
    driver.push(p);
    dxl::ReadTrace s = p;
    s.kind = dxl::TracedRead::slow;
    driver.push(s);
    sim::InstructionTrace e;
    e.seq = k;
    e.kind = sim::TracedInstruction::slow;  // the emulator's slow records first: order is free
    e.first_rx_ns = static_cast<std::int64_t>(20 + k) * kUs;
    emulator.push(e);
  }
  for (std::uint64_t k = 0; k < 2; ++k) {  // the last present read has no emulator record
    sim::InstructionTrace e;
    e.seq = k;
    e.first_rx_ns = static_cast<std::int64_t>(11 + k) * kUs;
    emulator.push(e);
  }
  const auto joined = sim::join_io_trace(driver, emulator, false);
  ASSERT_EQ(joined.size(), 6u);
  EXPECT_TRUE(joined[0].matched);
  EXPECT_EQ(joined[0].emulator.first_rx_ns, 11 * kUs);
  EXPECT_EQ(joined[1].emulator.first_rx_ns, 20 * kUs);
  EXPECT_FALSE(joined[4].matched);
  EXPECT_TRUE(joined[5].matched);
  const auto summary = sim::summarize(joined);
  EXPECT_EQ(summary.unmatched, 1u);
  EXPECT_EQ(summary.max_emulator_wake_ns, 10 * kUs);
  std::ostringstream csv;
  sim::write_io_trace_csv(csv, joined);
  std::size_t lines = 0;
  for (char c : csv.str()) lines += c == '\n';
  EXPECT_EQ(lines, 7u);  // header + one per read
}

TEST(HilIoTrace, RingKeepsTheNewest) {
  dxl::ReadTraceRing ring(3);
  for (std::uint64_t k = 0; k < 5; ++k) {
    dxl::ReadTrace r;
    r.seq = k;
    ring.push(r);
  }
  ASSERT_EQ(ring.size(), 3u);
  EXPECT_EQ(ring.pushed(), 5u);
  EXPECT_EQ(ring.at(0).seq, 2u);
  EXPECT_EQ(ring.at(2).seq, 4u);
}
