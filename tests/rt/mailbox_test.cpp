// Mailbox: latest value semantics, and two-thread stress (1e7 writes of a small payload, plus a
// SensorFrame-size payload) in which the reader checks every copy for tearing and for order.
#include "rt/mailbox.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "drivers/hardware_interface.hpp"
#include "tests/rt/stress_config.hpp"

namespace capstep::rt {
namespace {

template <std::size_t Words>
struct Snapshot {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, Words> payload{};
};

template <std::size_t Words>
void fill(Snapshot<Words>& s, std::uint64_t seq) {
  s.seq = seq;
  for (std::size_t i = 0; i < Words; ++i) s.payload[i] = test::payload_word(seq, i);
}

template <std::size_t Words>
bool intact(const Snapshot<Words>& s) {
  for (std::size_t i = 0; i < Words; ++i)
    if (s.payload[i] != test::payload_word(s.seq, i)) return false;
  return true;
}

TEST(RtMailbox, EmptyUntilFirstWriteThenLatestValue) {
  Mailbox<Snapshot<3>> box;
  Snapshot<3> s;
  s.seq = 77;
  EXPECT_EQ(box.version(), 0U);
  EXPECT_EQ(box.try_read(s), 0U);
  EXPECT_EQ(s.seq, 77U);  // untouched
  for (std::uint64_t i = 1; i <= 3; ++i) {
    Snapshot<3> w;
    fill(w, i * 10);
    box.write(w);
  }
  EXPECT_EQ(box.version(), 3U);
  EXPECT_EQ(box.read(s), 3U);
  EXPECT_EQ(s.seq, 30U);
  EXPECT_TRUE(intact(s));
}

TEST(RtMailbox, OddSizedPayloadRoundTrips) {
  struct Odd {
    std::array<char, 13> text;
  };
  Mailbox<Odd> box;
  Odd in{{'c', 'a', 'p', 's', 't', 'e', 'p', '-', 'o', 'd', 'd', '!', '\0'}};
  box.write(in);
  Odd out{};
  ASSERT_EQ(box.try_read(out), 1U);
  EXPECT_EQ(out.text, in.text);
}

TEST(RtMailbox, SensorFrameRoundTrips) {
  Mailbox<SensorFrame> box;
  SensorFrame in;
  in.stamp_ns = 123456789;
  in.joint_count = 20;
  in.q_rad[19] = -1.25;
  in.imu.gyro_in_imu_rad_s[2] = 0.5;
  in.status[3] = JointStatus::stale;
  box.write(in);
  SensorFrame out;
  ASSERT_EQ(box.read(out), 1U);
  EXPECT_EQ(out.stamp_ns, in.stamp_ns);
  EXPECT_EQ(out.q_rad[19], -1.25);
  EXPECT_EQ(out.imu.gyro_in_imu_rad_s[2], 0.5);
  EXPECT_EQ(out.status[3], JointStatus::stale);
}

// Writer publishes seq = 1..n; the reader must never see a torn copy nor a value older than one it
// already saw (each version maps to exactly one seq).
template <std::size_t Words>
void stress(std::uint64_t n) {
  Mailbox<Snapshot<Words>> box;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Snapshot<Words> s;
    for (std::uint64_t seq = 1; seq <= n; ++seq) {
      fill(s, seq);
      box.write(s);
    }
    done.store(true, std::memory_order_release);
  });
  Snapshot<Words> s;
  std::uint64_t last_seq = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t version_mismatch = 0;
  std::uint64_t reads = 0;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    const std::uint64_t v = box.try_read(s);
    if (v != 0) {
      ++reads;
      if (!intact(s)) ++torn;
      if (s.seq < last_seq) ++backwards;
      if (s.seq != v) ++version_mismatch;
      last_seq = s.seq;
    }
    if (finished) break;
  }
  writer.join();
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(backwards, 0U);
  EXPECT_EQ(version_mismatch, 0U);
  EXPECT_GT(reads, 0U);
  EXPECT_EQ(last_seq, n);  // the final read after `done` sees the last write
  EXPECT_EQ(box.version(), n);
}

TEST(RtMailbox, TwoThreadStressSmallPayload) { stress<6>(test::kStressMessages); }

TEST(RtMailbox, TwoThreadStressSensorFrameSizePayload) {
  constexpr std::size_t kWords = (sizeof(SensorFrame) + 7) / 8;
  stress<kWords>(test::kLargePayloadMessages);
}

}  // namespace
}  // namespace capstep::rt
