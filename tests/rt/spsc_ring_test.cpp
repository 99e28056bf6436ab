// SpscRing: capacity rules, FIFO order, drop counting, and two-thread stress (1e7 messages) with
// payload checksums that a torn or reordered element would break.
#include "rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <thread>

#include "tests/rt/stress_config.hpp"

namespace capstep::rt {
namespace {

struct Message {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, 3> payload{};
  std::uint64_t checksum = 0;
};

Message make_message(std::uint64_t seq) {
  Message m;
  m.seq = seq;
  m.checksum = seq;
  for (std::uint64_t i = 0; i < m.payload.size(); ++i) {
    m.payload[i] = test::payload_word(seq, i);
    m.checksum ^= m.payload[i];
  }
  return m;
}

bool intact(const Message& m) {
  std::uint64_t c = m.seq;
  for (std::uint64_t i = 0; i < m.payload.size(); ++i) {
    if (m.payload[i] != test::payload_word(m.seq, i)) return false;
    c ^= m.payload[i];
  }
  return c == m.checksum;
}

TEST(RtSpscRing, RejectsCapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(3), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1000), std::invalid_argument);
  EXPECT_EQ(SpscRing<int>(1).capacity(), 1U);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024U);
}

TEST(RtSpscRing, FifoOrderAndEveryFullPushCountsOneDrop) {
  SpscRing<int> ring(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_FALSE(ring.try_push(99));
  EXPECT_FALSE(ring.try_push(100));
  EXPECT_EQ(ring.dropped(), 2U);
  EXPECT_EQ(ring.size_approx(), 4U);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.try_pop(v));
  // Wrap-around keeps order.
  for (int round = 0; round < 10; ++round) {
    EXPECT_TRUE(ring.try_push(round));
    EXPECT_TRUE(ring.try_push(round + 100));
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, round);
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, round + 100);
  }
  EXPECT_EQ(ring.dropped(), 2U);
}

TEST(RtSpscRing, DestroysElementsItStillHolds) {
  auto counter = std::make_shared<int>(0);
  {
    SpscRing<std::shared_ptr<int>> ring(8);
    EXPECT_TRUE(ring.try_push(counter));
    EXPECT_TRUE(ring.try_push(counter));
    EXPECT_EQ(counter.use_count(), 3);
    std::shared_ptr<int> out;
    EXPECT_TRUE(ring.try_pop(out));
    out.reset();
    EXPECT_EQ(counter.use_count(), 2);
  }
  EXPECT_EQ(counter.use_count(), 1);
}

TEST(RtSpscRing, TwoThreadStressLosslessWhenProducerRetries) {
  SpscRing<Message> ring(1024);
  const std::uint64_t n = test::kStressMessages;
  std::thread producer([&] {
    for (std::uint64_t seq = 0; seq < n; ++seq) {
      const Message m = make_message(seq);
      while (!ring.try_push(m)) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t bad = 0;
  Message m;
  while (expected < n) {
    if (!ring.try_pop(m)) {
      std::this_thread::yield();
      continue;
    }
    if (m.seq != expected || !intact(m)) ++bad;
    expected = m.seq + 1;
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_FALSE(ring.try_pop(m));
  // Every refused push was retried, so drops count the retries, never a lost message.
  EXPECT_EQ(expected, n);
}

TEST(RtSpscRing, TwoThreadStressDropsAreCountedNeverSilent) {
  SpscRing<Message> ring(64);  // small, so the producer overruns the consumer often
  const std::uint64_t n = test::kStressMessages;
  std::atomic<bool> done{false};
  std::uint64_t accepted = 0;
  std::thread producer([&] {
    for (std::uint64_t seq = 0; seq < n; ++seq)
      accepted += ring.try_push(make_message(seq)) ? 1 : 0;
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0;
  std::uint64_t bad = 0;
  std::uint64_t last = 0;
  Message m;
  for (;;) {
    if (ring.try_pop(m)) {
      if (!intact(m) || (received > 0 && m.seq <= last)) ++bad;  // order kept across gaps
      last = m.seq;
      ++received;
    } else if (done.load(std::memory_order_acquire)) {
      if (!ring.try_pop(m)) break;
      if (!intact(m) || (received > 0 && m.seq <= last)) ++bad;
      last = m.seq;
      ++received;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(received + ring.dropped(), n);
}

}  // namespace
}  // namespace capstep::rt
