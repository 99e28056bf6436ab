// A reply that comes one request late (USB latency, an emulator not scheduled) must cost exactly
// the timeout of the read it belonged to: it is never taken for the next read's reply, never
// counted as a CRC error, and the bus resynchronises at once. The emulator holds the replies of
// one read and writes them only when the next instruction has arrived, just before answering it,
// so the late bytes land inside the next transaction's window every time (no timing involved).
#include <gtest/gtest.h>
#include <poll.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"

using namespace capstep;
using capstep::rt::kNsPerMs;
using capstep::rt::monotonic_now_ns;

namespace {

/// One MX-106(2.0) servo (Sync Read) on the emulator's socket line.
struct OneServoBus {
  explicit OneServoBus(std::uint32_t slow_period_cycles) : backend(1) {
    sim::EmulatedServoConfig e;
    e.id = 1;
    e.model_number = 321;
    sim::DxlBusEmulatorOptions eo;
    eo.transport = sim::DxlTransport::socket;
    emu = std::make_unique<sim::DxlBusEmulator>(std::vector{e}, backend, eo);
    emu->start();
    port = drivers::SerialPort::adopt(emu->take_client_fd(), 1'000'000, emu->slave_path());
    dxl::ServoConfig c;
    c.id = 1;
    dxl::BusMasterConfig bc;
    // Long enough that a loaded machine never turns a prompt reply into a timeout: only the
    // reply held back on purpose may be missed.
    bc.reply_margin_ns = 50 * kNsPerMs;
    bc.slow_period_cycles = slow_period_cycles;
    bus = std::make_unique<dxl::BusMaster>(port, std::vector{c}, bc);
    bus->configure();
  }
  bool read() { return bus->read(monotonic_now_ns() + 500 * kNsPerMs); }
  const dxl::ServoState& state() const { return bus->states()[0]; }

  sim::SimpleServoBackend backend;
  std::unique_ptr<sim::DxlBusEmulator> emu;
  drivers::SerialPort port;
  std::unique_ptr<dxl::BusMaster> bus;
};

std::int32_t ticks_of(double rad) {
  return static_cast<std::int32_t>(std::lround(dxl::rad_to_ticks(rad)));
}

}  // namespace

TEST(DxlLateReply, LatePresentReplyIsNotTakenForTheNextRead) {
  OneServoBus b(1'000'000);  // present reads only: each late reply lands in the next one
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(b.read());
  b.backend.set_position(0, 0.5);
  b.emu->answer_next_read_late();
  EXPECT_FALSE(b.read());  // its reply is held until the next instruction
  EXPECT_EQ(b.state().counters.timeouts, 1u);
  EXPECT_FALSE(b.state().fresh);
  b.backend.set_position(0, -0.5);
  ASSERT_TRUE(b.read());  // the late reply (+0.5 rad) arrives first, then this read's own
  EXPECT_TRUE(b.state().fresh);
  EXPECT_NEAR(b.state().position_ticks, ticks_of(-0.5), 1) << "the late reply was taken";
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(b.read());
  EXPECT_EQ(b.state().counters.timeouts, 1u);
  EXPECT_EQ(b.state().counters.crc_errors, 0u);
  EXPECT_EQ(b.bus->counters().stale_replies, 1u);
  EXPECT_EQ(b.bus->counters().late_bytes, 0u);
  EXPECT_EQ(b.bus->parser_counters().garbage_bytes, 0u);
}

TEST(DxlLateReply, LateSlowReplyIsNotTakenForTheNextPresentRead) {
  OneServoBus b(1);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(b.read());
  // One cycle by phases, to hold back the slow read's reply alone.
  const std::int64_t deadline = monotonic_now_ns() + 500 * kNsPerMs;
  b.bus->begin_read(deadline);
  for (int k = 0; k < 500 && !b.bus->take_read(); ++k) {
    pollfd p{b.bus->fd(), POLLIN, 0};
    poll(&p, 1, 10);
  }
  ASSERT_TRUE(b.bus->read_complete());
  b.emu->answer_next_read_late();  // the next instruction is this cycle's slow read
  b.bus->end_read(deadline);
  EXPECT_EQ(b.state().counters.timeouts, 1u);
  b.backend.set_position(0, 0.25);
  ASSERT_TRUE(b.read());  // the late slow reply arrives first, then this present read's
  EXPECT_NEAR(b.state().position_ticks, ticks_of(0.25), 1);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(b.read());
  EXPECT_EQ(b.state().counters.timeouts, 1u);
  EXPECT_EQ(b.state().counters.crc_errors, 0u);
  EXPECT_EQ(b.bus->counters().stale_replies, 1u);
  EXPECT_EQ(b.bus->counters().late_bytes, 0u);
}
