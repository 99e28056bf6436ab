// The CAN driver against a real kernel CAN stack: run inside a qemu guest with vcan0 up
// (scripts/vcan-qemu-run.sh). On a host without vcan0 every test skips.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "drivers/can/can_socket.hpp"
#include "drivers/can/imu_can.hpp"
#include "drivers/can/xsens.hpp"
#include "rt/clock.hpp"

using namespace capstep::can;

namespace {
const char* kIf = "vcan0";

bool have_vcan() { return if_nametoindex(kIf) != 0; }

/// Drains until `n` frames arrived or 2 s passed (TCG is slow).
std::size_t drain_until(CanSocket& s, std::span<Frame> out, std::size_t n) {
  std::size_t got = 0;
  const auto until = capstep::rt::monotonic_now_ns() + 2'000'000'000LL;
  while (got < n && capstep::rt::monotonic_now_ns() < until) {
    got += s.drain(out.subspan(got));
    if (got < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return got;
}
}  // namespace

#define REQUIRE_VCAN() \
  if (!have_vcan()) GTEST_SKIP() << "no vcan0 here (run under scripts/vcan-qemu-run.sh)"

TEST(Vcan, RoundTripWithTimestamps) {
  REQUIRE_VCAN();
  CanSocket tx = CanSocket::open_interface(kIf);
  CanSocket rx = CanSocket::open_interface(kIf);
  const std::uint8_t d[] = {1, 2, 3};
  ASSERT_TRUE(tx.send(0x123, d, 3));
  std::array<Frame, 4> out{};
  ASSERT_EQ(drain_until(rx, out, 1), 1u);
  EXPECT_EQ(out[0].can_id, 0x123u);
  EXPECT_EQ(out[0].len, 3);
  EXPECT_EQ(out[0].data[2], 3);
  EXPECT_GT(out[0].rx_realtime_ns, 0);  // SCM_TIMESTAMPNS from the kernel
}

TEST(Vcan, KernelFiltersAndUserFiltersAgree) {
  REQUIRE_VCAN();
  CanSocket tx = CanSocket::open_interface(kIf);
  CanSocket rx = CanSocket::open_interface(kIf);
  const Filter f[] = {{0x021, kExactSffMask}};
  ASSERT_TRUE(rx.set_filters(f));  // a real CAN_RAW socket filters in the kernel
  EXPECT_TRUE(rx.kernel_filtering());
  const std::uint8_t d[] = {0};
  tx.send(0x555, d, 1);
  tx.send(0x021 | CAN_EFF_FLAG, d, 1);  // extended, same low bits: the exact mask rejects it
  tx.send(0x021, d, 1);
  std::array<Frame, 8> out{};
  ASSERT_EQ(drain_until(rx, out, 1), 1u);
  EXPECT_EQ(out[0].can_id, 0x021u);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rx.drain(out), 0u);
  EXPECT_EQ(rx.counters().filtered_out, 0u);  // the kernel dropped them before user space
}

TEST(Vcan, LoopbackAndOwnMessages) {
  REQUIRE_VCAN();
  CanSocket a = CanSocket::open_interface(kIf);
  CanSocket b = CanSocket::open_interface(kIf);
  ASSERT_TRUE(a.set_recv_own_messages(true));
  const std::uint8_t d[] = {7};
  a.send(0x100, d, 1);
  std::array<Frame, 4> out{};
  EXPECT_EQ(drain_until(a, out, 1), 1u);  // own message echoed
  EXPECT_EQ(drain_until(b, out, 1), 1u);  // loopback on: the other socket sees it
  ASSERT_TRUE(a.set_loopback(false));
  a.send(0x101, d, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(b.drain(out), 0u);  // loopback off: on vcan nothing else reflects it
}

TEST(Vcan, ErrorMaskAccepted) {
  REQUIRE_VCAN();
  CanSocket s = CanSocket::open_interface(kIf);
  EXPECT_TRUE(s.set_error_mask(CAN_ERR_MASK));
  EXPECT_TRUE(s.set_error_mask(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED));
}

TEST(Vcan, RecvmmsgDrainsABurst) {
  REQUIRE_VCAN();
  CanSocket tx = CanSocket::open_interface(kIf);
  CanSocket rx = CanSocket::open_interface(kIf);
  for (int i = 0; i < 100; ++i) {
    const std::uint8_t d[] = {static_cast<std::uint8_t>(i)};
    ASSERT_TRUE(tx.send(0x200, d, 1)) << i;
  }
  std::array<Frame, 128> out{};
  ASSERT_EQ(drain_until(rx, out, 100), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)].data[0], i);
}

TEST(Vcan, ImuSamplesOverTheKernel) {
  REQUIRE_VCAN();
  CanSocket tx = CanSocket::open_interface(kIf);
  ImuCan imu(CanSocket::open_interface(kIf));
  imu.configure();
  std::uint8_t b[8];
  tx.send(0x005, b, encode_u32(1, b));
  tx.send(0x021, b, encode_quaternion({1, 0, 0, 0}, b));
  tx.send(0x032, b, encode_vector3({0.5, -1, 2}, kRateScale, b));
  tx.send(0x034, b, encode_vector3({0, 0, 9.80859375}, kAccScale, b));
  tx.send(0x7FF, b, 1);  // not an IMU ID
  tx.send(0x041, b, encode_vector3({0.25, -0.5, 1}, kMagScale, b));
  bool got = false;
  for (int i = 0; i < 200 && !got; ++i) {
    got = imu.poll();
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(got);
  capstep::ImuSample s;
  imu.fill(s);
  EXPECT_DOUBLE_EQ(s.acc_in_imu_m_s2[2], 9.80859375);
  EXPECT_DOUBLE_EQ(s.gyro_in_imu_rad_s[2], 2.0);
  EXPECT_TRUE(imu.socket().kernel_filtering());
}

TEST(Vcan, MissingInterfaceNamed) {
  REQUIRE_VCAN();
  try {
    CanSocket::open_interface("can7");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no such interface"), std::string::npos) << e.what();
  }
}
