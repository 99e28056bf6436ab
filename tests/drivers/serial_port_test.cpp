// The serial port against a pty (a pty accepts termios2 and BOTHER rates and ignores them).
#include <gtest/gtest.h>

#include <fcntl.h>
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
