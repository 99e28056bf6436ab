// The CAN socket over socketpair(AF_UNIX, SOCK_SEQPACKET), the stand-in for a CAN_RAW socket on a
// host without AF_CAN (protocols.md 5.2). Real-kernel behaviour is tested under qemu (tests/vcan).
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <stdexcept>

#include "drivers/can/can_socket.hpp"
#include "drivers/can/imu_can.hpp"

using namespace capstep::can;

namespace {
struct Pair {
  int fds[2] = {-1, -1};
  Pair() { EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds), 0); }
  ~Pair() {
    if (fds[1] >= 0) ::close(fds[1]);
  }
  void send(std::uint32_t id, std::initializer_list<std::uint8_t> data) const {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), f.data);
    ASSERT_EQ(::write(fds[1], &f, sizeof f), static_cast<ssize_t>(sizeof f));
  }
};
}  // namespace

TEST(CanSocket, OpenInterfaceGivesClearErrors) {
  try {
    CanSocket::open_interface("capstepcan9");
    FAIL() << "opened a CAN interface that does not exist";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    // Either the kernel lacks AF_CAN (the build host), or the interface does not exist.
    EXPECT_TRUE(m.find("EAFNOSUPPORT") != std::string::npos ||
                m.find("no such interface") != std::string::npos)
        << m;
  }
}

TEST(CanSocket, DrainsAllPendingFramesWithUserSpaceFilters) {
  Pair p;
  CanSocket s = CanSocket::adopt(p.fds[0]);
  const Filter f[] = {{0x021, kExactSffMask}, {0x030, 0x7F0}};
  EXPECT_FALSE(s.set_filters(f));  // EOPNOTSUPP on the pair: user space only
  EXPECT_FALSE(s.kernel_filtering());
  for (int i = 0; i < 100; ++i) p.send(i % 2 ? 0x021 : 0x555, {static_cast<std::uint8_t>(i)});
  p.send(0x034, {1, 2, 3});
  p.send(0x021 | CAN_EFF_FLAG, {9});  // extended ID with the same low bits: rejected
  std::array<Frame, 128> out{};
  const std::size_t n = s.drain(out);
  EXPECT_EQ(n, 51u);
  EXPECT_EQ(s.counters().filtered_out, 51u);
  EXPECT_EQ(out[0].data[0], 1);
  EXPECT_EQ(out[50].can_id, 0x034u);
  EXPECT_GT(out[0].rx_monotonic_ns, 0);
  EXPECT_GT(out[0].rx_realtime_ns, 0);  // SO_TIMESTAMPNS works on the pair too
  EXPECT_EQ(s.drain(out), 0u);  // empty queue: returns at once
}

TEST(CanSocket, DrainStopsWhenTheCallerIsFull) {
  Pair p;
  CanSocket s = CanSocket::adopt(p.fds[0]);
  for (int i = 0; i < 10; ++i) p.send(0x100, {static_cast<std::uint8_t>(i)});
  std::array<Frame, 4> out{};
  EXPECT_EQ(s.drain(out), 4u);
  EXPECT_EQ(s.drain(out), 4u);
  EXPECT_EQ(out[0].data[0], 4);
  EXPECT_EQ(s.drain(out), 2u);
}

TEST(CanSocket, ErrorFramesCountedAndSurfaced) {
  Pair p;
  CanSocket s = CanSocket::adopt(p.fds[0]);
  p.send(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0});
  p.send(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_OVERFLOW, 0, 0, 0, 0, 0, 0});
  p.send(CAN_ERR_FLAG | CAN_ERR_BUSOFF | CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 255, 12});
  std::array<Frame, 8> out{};
  EXPECT_EQ(s.drain(out), 0u);  // error frames are not data
  EXPECT_EQ(s.counters().error_frames, 3u);
  EXPECT_EQ(s.counters().error_passive, 1u);
  EXPECT_EQ(s.counters().rx_overflow, 1u);
  EXPECT_EQ(s.counters().bus_off, 1u);
  EXPECT_TRUE(s.state().bus_off);
  EXPECT_TRUE(s.state().error_passive);
  EXPECT_EQ(s.state().tx_error_count, 255);
  p.send(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0});
  s.drain(out);
  EXPECT_EQ(s.counters().restarted, 1u);
  EXPECT_FALSE(s.state().bus_off);
  Frame e;
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  EXPECT_EQ(describe_error_frame(e), "bus off");
}

TEST(CanSocket, WrongRecordSizesCounted) {
  Pair p;
  CanSocket s = CanSocket::adopt(p.fds[0]);
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::write(p.fds[1], junk, sizeof junk), 5);
  std::array<Frame, 4> out{};
  EXPECT_EQ(s.drain(out), 0u);
  EXPECT_EQ(s.counters().bad_records, 1u);
}

TEST(CanSocket, SendReachesThePeer) {
  Pair p;
  CanSocket s = CanSocket::adopt(p.fds[0]);
  const std::uint8_t d[] = {0xDE, 0xAD};
  ASSERT_TRUE(s.send(0x123, d, 2));
  can_frame f{};
  ASSERT_EQ(::read(p.fds[1], &f, sizeof f), static_cast<ssize_t>(sizeof f));
  EXPECT_EQ(f.can_id, 0x123u);
  EXPECT_EQ(f.len, 2);
  EXPECT_EQ(f.data[1], 0xAD);
}

TEST(ImuCan, CompleteSamplesStaleAndAge) {
  Pair p;
  ImuCan imu(CanSocket::adopt(p.fds[0]));
  imu.configure();
  capstep::ImuSample out;
  EXPECT_FALSE(imu.poll());
  imu.fill(out);
  EXPECT_FALSE(out.valid);
  p.send(0x005, {0, 0, 0, 1});
  p.send(0x021, {0x7F, 0xFF, 0, 0, 0, 0, 0, 0});
  p.send(0x032, {0x01, 0x00, 0xFE, 0x00, 0x04, 0x00});
  p.send(0x034, {0, 0, 0, 0, 0x09, 0xCF});
  p.send(0x041, {0x01, 0x00, 0xFE, 0x00, 0x04, 0x00});
  p.send(0x7FF, {1});  // not an IMU message: filtered out
  EXPECT_TRUE(imu.poll());
  imu.fill(out);
  EXPECT_TRUE(out.valid);
  EXPECT_FALSE(out.stale);
  EXPECT_EQ(out.age_cycles, 0u);
  EXPECT_DOUBLE_EQ(out.acc_in_imu_m_s2[2], 9.80859375);
  EXPECT_DOUBLE_EQ(out.gyro_in_imu_rad_s[1], -1.0);
  EXPECT_DOUBLE_EQ(out.mag_in_imu[0], 0.25);
  EXPECT_TRUE(out.has_orientation);
  EXPECT_EQ(imu.socket().counters().filtered_out, 1u);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(imu.poll());
  imu.fill(out);
  EXPECT_TRUE(out.valid);
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(out.age_cycles, 3u);
}

TEST(CanSocket, UnixSocketHookReceivesFramesFromAnotherEnd) {
  const std::string path = "/tmp/capstep_can_unix_test.sock";
  ::unlink(path.c_str());
  const int listener = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  ASSERT_GE(listener, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, path.c_str());
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(listener, 1), 0);
  CanSocket s = CanSocket::open_unix(path);
  const int served = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(served, 0);
  can_frame f{};
  f.can_id = 0x21;
  f.len = 2;
  f.data[0] = 7;
  ASSERT_EQ(::write(served, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  std::array<Frame, 4> out{};
  std::size_t n = 0;
  for (int i = 0; i < 100 && n == 0; ++i) {
    n = s.drain(out);
    if (n == 0) ::usleep(1000);
  }
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(out[0].can_id, 0x21u);
  EXPECT_EQ(out[0].data[0], 7);
  ::close(served);
  ::close(listener);
  ::unlink(path.c_str());
}

TEST(CanSocket, UnixSocketHookWithoutServerSaysStartTheEmulator) {
  try {
    CanSocket::open_unix("/tmp/capstep_nothing_here.sock");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("CAN unix socket /tmp/capstep_nothing_here.sock"), std::string::npos) << m;
    EXPECT_NE(m.find("start the emulator first"), std::string::npos) << m;
  }
}
