// End to end: `capstep dxl` against `capstep dxl emulate` (emulated servos on a pty).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>

namespace {
struct Result {
  int code;
  std::string out;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(CAPSTEP_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 512> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

/// `capstep dxl emulate` as a child process; the slave path is its first stdout line.
struct Emulator {
  pid_t pid = -1;
  std::string path;
  explicit Emulator(const std::string& args) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    pid = fork();
    if (pid == 0) {
      dup2(fds[1], 1);
      ::close(fds[0]);
      execl(CAPSTEP_EXE, CAPSTEP_EXE, "dxl", "emulate", "--seconds", "60", "--servos", "3",
            args.empty() ? nullptr : args.c_str(), nullptr);
      _exit(127);
    }
    ::close(fds[1]);
    char c;
    while (::read(fds[0], &c, 1) == 1 && c != '\n') path += c;
    ::close(fds[0]);
  }
  ~Emulator() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      int st;
      waitpid(pid, &st, 0);
    }
  }
  /// Generous reply timeout: CI machines are shared and the emulator may answer late.
  std::string port() const { return "dxl --timeout-ms 1000 --port " + path + " "; }
};
}  // namespace

TEST(DxlTool, ScanPingReadWriteMonitorAgainstTheEmulator) {
  Emulator emu("");
  ASSERT_EQ(emu.path.rfind("/dev/pts/", 0), 0u) << emu.path;
  Result r = run(emu.port() + "scan --bauds 57600 1000000");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ID   3  XM430-W210"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 servo(s) found"), std::string::npos) << r.out;
  r = run(emu.port() + "ping 2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("model 1030"), std::string::npos) << r.out;
  r = run("dxl write 3 goal_position 1024 --timeout-ms 1000 --port " + emu.path);  // options after the command
  EXPECT_EQ(r.code, 0) << r.out;
  r = run(emu.port() + "torque 3 on");
  EXPECT_EQ(r.code, 0) << r.out;
  r = run(emu.port() + "read 3 present_position");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("present_position = 1024"), std::string::npos) << r.out;
  r = run(emu.port() + "monitor --once");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("90.00"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("on"), std::string::npos) << r.out;
}

TEST(DxlTool, ClearErrors) {
  Emulator emu("");
  Result r = run(emu.port() + "read 1 goal_postion");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("did you mean goal_position"), std::string::npos) << r.out;
  r = run(emu.port() + "ping 42");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no reply from servo ID 42"), std::string::npos) << r.out;
  r = run(emu.port() + "torque 1 on");
  r = run(emu.port() + "write 1 return_delay_time 0");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("access error"), std::string::npos) << r.out;
  r = run("dxl --port /dev/ttyCAPSTEP_NONE ping 1");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no such device"), std::string::npos) << r.out;
  r = run("dxl --port /dev/null ping 1");
  EXPECT_NE(r.out.find("not a tty"), std::string::npos) << r.out;
}

TEST(DxlTool, ChangeIdAndBaud) {
  Emulator emu("");
  Result r = run(emu.port() + "set-id 1 20");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(run(emu.port() + "ping 20").code, 0);
  EXPECT_EQ(run(emu.port() + "ping 1").code, 2);
  r = run(emu.port() + "set-baud 2 57600");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(run(emu.port() + "ping 2").code, 2);
  EXPECT_EQ(run(emu.port() + "--baud 57600 ping 2").code, 0);
  r = run(emu.port() + "scan --bauds 57600 1000000");
  EXPECT_NE(r.out.find("ID   2  XM430-W210    firmware  48    57600 baud"), std::string::npos) << r.out;
  EXPECT_EQ(run(emu.port() + "reboot 3").code, 0);
}

TEST(DxlTool, HilSoakSmoke) {
  const Result r = run("dxl hil-soak --seconds 1 --rate 100 --servos 4 --remove 2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("counted"), std::string::npos) << r.out;
  // The removed servo misses every cycle's read (a cycle that overran under load may retry it
  // once more) and never answers.
  unsigned long long misses = 0, cycles = 0, answers = 1;
  const auto at = r.out.find("removed servo 2");
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "removed servo 2 %llu misses in %llu cycles, %llu answers",
                        &misses, &cycles, &answers),
            3)
      << r.out;
  EXPECT_EQ(cycles, 100u) << r.out;
  EXPECT_GE(misses, cycles) << r.out;
  EXPECT_LE(misses, 2 * cycles) << r.out;
  EXPECT_EQ(answers, 0u) << r.out;
  EXPECT_NE(r.out.find("allocations after warm-up 0"), std::string::npos) << r.out;
}
