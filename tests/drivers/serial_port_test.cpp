// The serial port against a pty (a pty accepts termios2 and BOTHER rates and ignores them).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"

using capstep::drivers::SerialOptions;
using capstep::drivers::SerialPort;
using capstep::rt::kNsPerMs;
using capstep::rt::monotonic_now_ns;

namespace {
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    EXPECT_GE(master, 0);
    grantpt(master);
    unlockpt(master);
    slave = ptsname(master);
  }
  ~Pty() { ::close(master); }
};

std::string error_of(const std::string& path) {
  try {
    SerialPort p(path, SerialOptions{});
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SerialPort, OpensPtyAtArbitraryBaudAndMovesBytes) {
  Pty pty;
  SerialOptions opt;
  opt.baud = 4'500'000;
  SerialPort port(pty.slave, opt);
  EXPECT_EQ(port.baud(), 4'500'000u);
  port.set_baud(3'000'000);  // a non-standard BOTHER rate is accepted
  const std::uint8_t out[] = {0xFF, 0xFF, 0xFD, 0x00, 0x0A};  // raw: no CR/LF translation
  ASSERT_TRUE(port.write_all(out, sizeof out, monotonic_now_ns() + 100 * kNsPerMs));
  std::uint8_t got[16];
  ssize_t n = 0;
  const auto until = monotonic_now_ns() + 500 * kNsPerMs;
  while (n < 5 && monotonic_now_ns() < until) {
    const ssize_t r = ::read(pty.master, got + n, sizeof got - static_cast<std::size_t>(n));
    if (r > 0) n += r;
  }
  ASSERT_EQ(n, 5);
  EXPECT_EQ(0, std::memcmp(got, out, 5));
  const std::uint8_t back[] = {0x0D, 0x11, 0x13};  // CR, XON, XOFF pass through untouched
  ASSERT_EQ(::write(pty.master, back, 3), 3);
  std::uint8_t in[8];
  const long r = port.read_some(in, sizeof in, monotonic_now_ns() + 200 * kNsPerMs);
  ASSERT_EQ(r, 3);
  EXPECT_EQ(0, std::memcmp(in, back, 3));
}

TEST(SerialPort, ReadTimesOutAtTheDeadline) {
  Pty pty;
  SerialPort port(pty.slave, SerialOptions{});
  std::uint8_t in[8];
  const auto t0 = monotonic_now_ns();
  EXPECT_EQ(port.read_some(in, sizeof in, t0 + 3 * kNsPerMs), 0);
  const auto waited = monotonic_now_ns() - t0;
  EXPECT_GE(waited, 3 * kNsPerMs);
  EXPECT_LT(waited, 500 * kNsPerMs);  // bounded (generous: CI machines are shared)
  // A deadline already past returns at once.
  EXPECT_EQ(port.read_some(in, sizeof in, t0), 0);
}

TEST(SerialPort, ClearErrors) {
  EXPECT_NE(error_of("/dev/ttyDOESNOTEXIST").find("no such device"), std::string::npos);
  EXPECT_NE(error_of("/dev/null").find("not a tty"), std::string::npos);
  if (geteuid() != 0) {
    const auto f = std::filesystem::temp_directory_path() / "capstep_noperm";
    std::ofstream(f.string()) << "x";
    std::filesystem::permissions(f, std::filesystem::perms::none);
    EXPECT_NE(error_of(f.string()).find("dialout"), std::string::npos);
    std::filesystem::remove(f);
  }
}

TEST(SerialPort, APortAnotherProcessHoldsIsBusy) {
  Pty pty;
  SerialPort first(pty.slave, SerialOptions{});
  const std::string e = error_of(pty.slave);
  EXPECT_NE(e.find("serial port " + std::string(pty.slave) + ": busy, another process has it open"),
            std::string::npos) << e;
  EXPECT_NE(e.find("fuser -v"), std::string::npos) << e;
  first.close();
  EXPECT_NO_THROW(SerialPort(pty.slave, SerialOptions{}));  // the lock went with the fd
}

TEST(SerialPort, LatencyTimerRead) {
  const auto root = std::filesystem::temp_directory_path() / "capstep_sysfs_test";
  std::filesystem::create_directories(root / "ttyUSB7");
  std::ofstream(root / "ttyUSB7" / "latency_timer") << "16\n";
  EXPECT_EQ(capstep::drivers::read_latency_timer_ms("/dev/ttyUSB7", root.string()), 16);
  EXPECT_EQ(capstep::drivers::read_latency_timer_ms("/dev/ttyUSB8", root.string()), -1);
  std::filesystem::remove_all(root);
}

TEST(SerialPort, WireTime) {
  Pty pty;
  SerialOptions opt;
  opt.baud = 1'000'000;
  SerialPort port(pty.slave, opt);
  EXPECT_EQ(port.wire_time_ns(100), 1'000'000);  // 100 bytes x 10 bits at 1 Mbit/s = 1 ms
}

TEST(SerialPort, AdoptsAByteStreamThatIsNotATty) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  SerialPort port = SerialPort::adopt(fds[0], 3'000'000, "emulator socket");
  EXPECT_EQ(port.path(), "emulator socket");
  EXPECT_EQ(port.wire_time_ns(3), 10'000);  // 3 bytes x 10 bits at 3 Mbit/s
  EXPECT_NE(fcntl(port.fd(), F_GETFL) & O_NONBLOCK, 0);  // made non-blocking
  const std::uint8_t out[] = {0xFF, 0xFF, 0xFD};
  ASSERT_TRUE(port.write_all(out, sizeof out, monotonic_now_ns() + 100 * kNsPerMs));
  std::uint8_t got[8];
  ASSERT_EQ(::read(fds[1], got, sizeof got), 3);
  EXPECT_EQ(0, std::memcmp(got, out, 3));
  EXPECT_THROW(SerialPort::adopt(-1, 1'000'000, "x"), std::invalid_argument);
  EXPECT_THROW(SerialPort::adopt(fds[1], 0, "x"), std::invalid_argument);
  ::close(fds[1]);
}

TEST(SerialPort, SpinningReadTakesBytesAndStillEndsAtTheDeadline) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  SerialPort port = SerialPort::adopt(fds[0], 1'000'000, "socket");
  std::uint8_t in[8];
  // Sleep 2 ms, then spin 3 ms, then sleep again: nothing arrives, the read ends at 8 ms.
  auto t0 = monotonic_now_ns();
  EXPECT_EQ(port.read_some(in, sizeof in, t0 + 8 * kNsPerMs, t0 + 2 * kNsPerMs, t0 + 5 * kNsPerMs),
            0);
  auto waited = monotonic_now_ns() - t0;
  EXPECT_GE(waited, 8 * kNsPerMs);
  EXPECT_LT(waited, 500 * kNsPerMs);
  // A spin window reaching past the deadline still ends at the deadline.
  t0 = monotonic_now_ns();
  EXPECT_EQ(port.read_some(in, sizeof in, t0 + 3 * kNsPerMs, t0, t0 + 50 * kNsPerMs), 0);
  waited = monotonic_now_ns() - t0;
  EXPECT_GE(waited, 3 * kNsPerMs);
  EXPECT_LT(waited, 40 * kNsPerMs);
  // Bytes written during the spin are returned.
  const std::uint8_t b[] = {1, 2};
  ASSERT_EQ(::write(fds[1], b, 2), 2);
  t0 = monotonic_now_ns();
  EXPECT_EQ(port.read_some(in, sizeof in, t0 + 100 * kNsPerMs, t0, t0 + 100 * kNsPerMs), 2);
  ::close(fds[1]);
}
