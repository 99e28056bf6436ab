// `capstep run --hw real --hardware FILE` end to end: the robot's devices are emulated in this
// process (sim/hil/emulated_robot: a Dynamixel bus on a pty, the CAN IMU on a unix socket, the ODE
// world behind them), the hardware file points at them, and the real start-up, loop and shutdown
// run in a `capstep` child process that knows nothing of the emulation but the device paths.
// The emulator's record of the servo writes shows what reached the servos: torque on after the
// goals, the crouch pose reached, torque off last. Then every refusal of start-up: one line naming
// the device and the fix, exit code 3.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "cli.hpp"
#include "control/model/robot_model.hpp"
#include "control/motion/pose_ramp.hpp"
#include "drivers/dxl/client.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/serial_port.hpp"
#include "sim/hil/emulated_robot.hpp"
#include "sim/sim_config.hpp"
#include "tools/process/hardware_config.hpp"

namespace capstep {
namespace {

namespace fs = std::filesystem;
const std::string kSource = CAPSTEP_SOURCE_DIR;

const control::RobotModel& robot() {
  static const control::RobotModel m =
      control::RobotModel::load(kSource + "/models/teensize.urdf", kSource + "/config/robot.yaml");
  return m;
}

sim::SimConfig sim_config() { return sim::load_sim_config(kSource + "/config/sim.yaml"); }

std::string shipped_hardware() { return test::read_text(kSource + "/config/hardware.yaml"); }

/// A `capstep` child with its output (stdout + stderr) collected by a thread.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(CAPSTEP_EXE));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(CAPSTEP_EXE, argv.data());
      _exit(127);
    }
    close(fds[1]);
    reader_ = std::thread([this, fd = fds[0]] {
      char buf[4096];
      for (;;) {
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n <= 0) break;
        std::lock_guard lock(mutex_);
        output_.append(buf, static_cast<std::size_t>(n));
      }
      close(fd);
    });
  }
  ~Child() {
    if (!exited_) {
      kill(pid_, SIGKILL);
      wait(1.0);
    }
    if (reader_.joinable()) reader_.join();
  }
  std::string output() {
    std::lock_guard lock(mutex_);
    return output_;
  }
  /// Waits until the output contains `text` or `timeout_s` passes.
  bool wait_for(const std::string& text, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      if (output().find(text) != std::string::npos) return true;
      if (exited_ || poll_exit()) return output().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  void signal(int sig) { kill(pid_, sig); }
  /// Exit status, or -1 when it did not exit normally within `timeout_s`.
  int wait(double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!exited_ && std::chrono::steady_clock::now() < until) {
      if (poll_exit()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (exited_ && reader_.joinable()) reader_.join();
    return exited_ ? status_ : -1;
  }

 private:
  bool poll_exit() {
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) != pid_) return false;
    exited_ = true;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return true;
  }
  pid_t pid_ = -1;
  std::thread reader_;
  std::mutex mutex_;
  std::string output_;
  bool exited_ = false;
  int status_ = -1;
};

/// Emulated devices and a hardware file pointing at them.
struct Bench {
  explicit Bench(const std::string& name, sim::EmulatedRobotOptions o = {}) {
    o.imu_socket = "/tmp/capstep_" + name + ".sock";
    robot_devices = std::make_unique<sim::EmulatedRobot>(robot(), sim_config(), o);
    dir = test::fresh_path("capstep_" + name);
    fs::create_directories(dir);
    hardware = dir / "hardware.yaml";
    write_hardware(robot_devices->hardware_yaml(robot(), shipped_hardware()));
  }
  void write_hardware(const std::string& text) {
    std::ofstream(hardware) << text;
  }
  std::vector<std::string> run_args(const std::string& duration = "0") const {
    return {"run",        "--hw",        "real",      "--hardware", hardware.string(),
            "--duration", duration,      "--no-png",  "--no-learner-file",
            "--stand",    "1",           "--out",     (dir / "out").string()};
  }
  std::unique_ptr<sim::EmulatedRobot> robot_devices;
  fs::path dir;
  fs::path hardware;
};

/// Lets `capstep` step for `seconds`, then sends SIGTERM; returns its exit status, its output in
/// `out`.
int step_then_sigterm(Child& capstep, int seconds, std::string& out) {
  EXPECT_TRUE(capstep.wait_for("  stepping  ", 30.0)) << capstep.output();
  std::this_thread::sleep_for(std::chrono::seconds(seconds));
  capstep.signal(SIGTERM);
  const int status = capstep.wait(30.0);
  out = capstep.output();
  return status;
}

std::size_t servo_of(const std::string& joint, int which = 0) {
  const std::size_t j = robot().joint_index(joint);
  std::size_t i = 0;
  for (std::size_t k = 0; k < j; ++k) i += robot().joint(k).servo.count;
  return i + static_cast<std::size_t>(which);
}

// Goal speeds are judged over windows this long of the writes' delivery times, against the
// motion's bound plus what a skew of the deliveries (the goals follow the loop's clock, the
// trace the emulator's) can add on a loaded machine: 8 %, 48 ms over a window; a jump of
// 0.05 rad still shows as 0.08 rad/s too fast.
constexpr std::int64_t kSpeedWindowNs = 600'000'000;
constexpr double kKneeSpeedBound = 0.6 * 1.08;

TEST(RunReal, StartsUpStepsAndShutsDownThroughStandAndSitWithTorqueOffLast) {
  Bench bench("run_real_e2e");
  // The robot lies in the crouch when capstep starts, as it was left by the last shutdown: the
  // emulated servos take it there slowly (a robot set down, not a fall).
  const tools::HardwareConfig hw =
      tools::load_hardware_config(kSource + "/config/hardware.yaml", robot());
  control::PoseRamp set_down;
  set_down.plan(robot().standing_pose(), hw.crouch_q_rad, robot().dof(), {0.5, 2.0});
  control::PoseRamp::Pose q{};
  for (double t = 0.0; t <= set_down.duration_s() + 0.01; t += 0.01) {
    set_down.sample(t, q);
    bench.robot_devices->world().hold_pose(q, robot().dof());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(bench.robot_devices->world().falls(), 0u) << "the emulated robot fell sitting down";
  const std::size_t knee_servo = servo_of("left_knee");
  bench.robot_devices->record().trace(knee_servo);
  const auto t0 = std::chrono::steady_clock::now();
  Child capstep(bench.run_args());
  ASSERT_TRUE(capstep.wait_for("state: running", 20.0)) << capstep.output();
  std::string out;
  EXPECT_EQ(step_then_sigterm(capstep, 8, out), 0) << out;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 50.0);

  // Every state, in order.
  std::size_t at = 0;
  for (const char* s :
       {"state: open_devices", "state: probe_servos", "state: check_supply",
        "state: configure_servos", "state: enable_torque", "state: standing_up", "state: running",
        "shutdown: signal", "state: finishing_step", "state: standing at", "state: sitting_down",
        "state: torque_off", "state: done"}) {
    const std::size_t p = out.find(s, at);
    ASSERT_NE(p, std::string::npos) << s << " missing or out of order in:\n" << out;
    at = p;
  }
  // It stepped.
  const std::size_t steps_at = out.find("  steps               ");
  ASSERT_NE(steps_at, std::string::npos) << out;
  EXPECT_GE(std::stoi(out.substr(steps_at + 22)), 8) << out;
  EXPECT_NE(out.find("loop allocations    0 after warm-up"), std::string::npos) << out;
  // 24 servos on one bus at 4 Mbit/s need ~1.7 ms of wire per cycle: a real wire would not carry
  // 1 kHz (the pty does), and start-up says so.
  EXPECT_NE(out.find("capstep run: warning: one cycle's servo traffic takes 1."), std::string::npos)
      << out;

  // What reached the servos: per servo torque on once (after goals were written), then torque off
  // last, at the crouch pose.
  const auto events = bench.robot_devices->record().torque_events();
  const std::size_t servos = bench.robot_devices->world().servo_configs().size();
  std::vector<int> ons(servos, 0), offs_after_on(servos, 0);
  std::vector<const sim::RecordingServoBackend::TorqueEvent*> last(servos, nullptr);
  for (const auto& e : events) {
    if (e.on) {
      ++ons[e.servo];
      EXPECT_GE(e.goal_writes, 1u) << "servo " << e.servo << ": torque on before any goal";
    } else if (ons[e.servo] > 0) {
      ++offs_after_on[e.servo];
    }
    last[e.servo] = &e;
  }
  const auto& configs = bench.robot_devices->world().servo_configs();
  for (std::size_t i = 0; i < servos; ++i) {
    ASSERT_NE(last[i], nullptr) << "servo " << i << " never switched";
    EXPECT_EQ(ons[i], 1) << "servo ID " << int(configs[i].id);
    EXPECT_GE(offs_after_on[i], 1) << "servo ID " << int(configs[i].id);
    EXPECT_FALSE(last[i]->on) << "servo ID " << int(configs[i].id) << ": torque not off last";
  }
  // The first torque off after the run found the knees at the crouch (80 deg in the shipped
  // file), not at the standing pose (40 deg): the sit-down happened before it.
  for (const char* knee : {"left_knee", "right_knee"}) {
    const std::size_t i = servo_of(knee);
    const auto& c = configs[i];
    const double joint_rad = c.direction * last[i]->goal_rad + c.zero_offset_rad;
    EXPECT_NEAR(joint_rad * 180.0 / 3.14159265358979, 80.0, 1.0) << knee;
  }
  // The stand-up as the knee servo received it: the first goal is where the knee was (goals =
  // present positions before torque on: no jump), and over the first 1.2 s (the move from 80 to
  // 40 deg takes 1.46 s) the knee straightens within the velocity bound.
  {
    const auto stand = bench.robot_devices->record().traced_goals();
    ASSERT_GT(stand.size(), 100u);
    const auto& c = configs[knee_servo];
    auto joint = [&](double servo_rad) { return c.direction * servo_rad + c.zero_offset_rad; };
    const double crouch_rad = hw.crouch_q_rad[robot().joint_index("left_knee")];
    EXPECT_NEAR(joint(stand.front().goal_rad), crouch_rad, 3.0 * M_PI / 180.0)
        << "the first goal is the present position";
    std::size_t end = 0;
    while (end < stand.size() && stand[end].t_ns < stand.front().t_ns + 1'200'000'000) ++end;
    EXPECT_LT(joint(stand[end - 1].goal_rad) - joint(stand.front().goal_rad), -0.3)
        << "the knee straightened";
    // Delivery jitter: 10 ms, or the longest gap between two writes (plus two periods) when the
    // loaded machine delayed the loop longer (the goals follow the loop's clock, the trace the
    // delivery); judged over kSpeedWindowNs windows.
    std::int64_t gap = 0;
    for (std::size_t a = 1; a < end; ++a) gap = std::max(gap, stand[a].t_ns - stand[a - 1].t_ns);
    const double jitter = std::max(0.010, static_cast<double>(gap) * 1e-9 + 0.002);
    double worst = 0.0;
    for (std::size_t a = 0, b = 0; a < end; ++a) {
      while (b < end && stand[b].t_ns < stand[a].t_ns + kSpeedWindowNs) ++b;
      if (b == end) break;
      const double dt = static_cast<double>(stand[b].t_ns - stand[a].t_ns) * 1e-9;
      worst = std::max(worst, std::abs(joint(stand[b].goal_rad) - joint(stand[a].goal_rad)) /
                                  (dt + jitter));
    }
    EXPECT_LE(worst, kKneeSpeedBound)
        << "knee goal faster than motion.max_joint_velocity_rad_s standing up";
    EXPECT_GT(worst, 0.3);
  }

  // The sit-down as the knee servo received it: the last 1.2 s before torque went off lie within
  // the move (40 -> 80 deg at 0.6 rad/s and 2 rad/s^2 takes 1.46 s). Its goal
  // moved no faster than the bound (over kSpeedWindowNs windows, allowing the delivery jitter of the writes,
  // see above), and it did move.
  const auto trace = bench.robot_devices->record().traced_goals();
  ASSERT_GT(trace.size(), 1000u);
  const auto& kc = configs[knee_servo];
  auto joint_of = [&](double servo_rad) { return kc.direction * servo_rad + kc.zero_offset_rad; };
  std::size_t end = trace.size();  // up to the torque off (goals after it move nothing)
  while (end > 0 && trace[end - 1].t_ns >= last[knee_servo]->t_ns) --end;
  ASSERT_GT(end, 0u);
  const std::int64_t t_end = trace[end - 1].t_ns;
  std::size_t begin = end - 1;
  while (begin > 0 && trace[begin - 1].t_ns > t_end - 1'200'000'000) --begin;
  EXPECT_GT(joint_of(trace[end - 1].goal_rad) - joint_of(trace[begin].goal_rad), 0.3)
      << "the knee bent over the last 1.2 s of the sit-down";
  std::int64_t max_gap = 0;
  for (std::size_t a = begin + 1; a < end; ++a) max_gap = std::max(max_gap, trace[a].t_ns - trace[a - 1].t_ns);
  const double jitter = std::max(0.010, static_cast<double>(max_gap) * 1e-9 + 0.002);  // as above
  double worst = 0.0, worst_dt = 0.0;
  std::size_t worst_at = begin;
  for (std::size_t a = begin, b = begin; a < end; ++a) {
    while (b < end && trace[b].t_ns < trace[a].t_ns + kSpeedWindowNs) ++b;
    if (b == end) break;
    const double dt = static_cast<double>(trace[b].t_ns - trace[a].t_ns) * 1e-9;
    const double dq = std::abs(joint_of(trace[b].goal_rad) - joint_of(trace[a].goal_rad));
    if (dq / (dt + jitter) > worst) {
      worst = dq / (dt + jitter);
      worst_at = a;
      worst_dt = dt;
    }
  }
  EXPECT_LE(worst, kKneeSpeedBound)
      << "knee goal faster than motion.max_joint_velocity_rad_s at sample "
                        << worst_at - begin << " of " << end - begin << ", window " << worst_dt
                        << " s; longest gap between writes " << max_gap * 1e-9 << " s";
  EXPECT_GT(worst, 0.3);

  // Start-up set the control table: status return level 1 (from 2), return delay 0.
  drivers::SerialOptions so;
  so.baud = 4'000'000;
  drivers::SerialPort port(bench.robot_devices->servo_port(), so);
  dxl::Client client(port);
  std::vector<std::uint8_t> v;
  ASSERT_EQ(client.read(configs[0].id, dxl::addr::kStatusReturnLevel, 1, v), dxl::TxResult::ok);
  EXPECT_EQ(v[0], 1);
  ASSERT_EQ(client.read(configs[0].id, dxl::addr::kTorqueEnable, 1, v), dxl::TxResult::ok);
  EXPECT_EQ(v[0], 0) << "torque is off after the run";
}

TEST(RunReal, RunsOnThreeBuses) {
  sim::EmulatedRobotOptions o;
  o.buses = 3;
  Bench bench("run_real_three_buses", o);
  ASSERT_EQ(bench.robot_devices->bus_count(), 3u);
  Child capstep(bench.run_args());
  std::string out;
  EXPECT_EQ(step_then_sigterm(capstep, 3, out), 0) << out;
  EXPECT_NE(out.find("state: done"), std::string::npos) << out;
  for (std::size_t b = 0; b < 3; ++b)
    EXPECT_NE(out.find("bus emulated_" + std::to_string(b) + " (" +
                       bench.robot_devices->servo_port(b) + ", 4000000 baud)"),
              std::string::npos) << out;
  const auto events = bench.robot_devices->record().torque_events();
  const std::size_t servos = bench.robot_devices->world().servo_configs().size();
  std::vector<int> last(servos, -1);
  for (const auto& e : events) last[e.servo] = e.on ? 1 : 0;
  for (std::size_t i = 0; i < servos; ++i) EXPECT_EQ(last[i], 0) << "servo " << i << " on every bus";
}

TEST(RunReal, SecondSignalDisablesTorqueAtOnce) {
  Bench bench("run_real_second_signal");
  Child capstep(bench.run_args());
  ASSERT_TRUE(capstep.wait_for("state: running", 20.0)) << capstep.output();
  capstep.signal(SIGINT);
  ASSERT_TRUE(capstep.wait_for("shutdown: signal", 5.0)) << capstep.output();
  capstep.signal(SIGINT);
  EXPECT_EQ(capstep.wait(20.0), 0) << capstep.output();
  const std::string out = capstep.output();
  EXPECT_NE(out.find("shutdown: second signal: torque off now"), std::string::npos) << out;
  EXPECT_EQ(out.find("state: sitting_down"), std::string::npos) << "no sit-down after the second signal:\n"
                                                                << out;
  EXPECT_NE(out.find("state: torque_off"), std::string::npos) << out;
  const auto events = bench.robot_devices->record().torque_events();
  ASSERT_FALSE(events.empty());
  EXPECT_FALSE(events.back().on);
}

TEST(RunReal, ASignalDuringStartUpStopsItBeforeTorque) {
  Bench bench("run_real_signal_in_startup");
  sim::DxlFaults slow;  // every reply 20 ms late: probing 24 servos takes half a second
  slow.delay_status = 1.0;
  slow.delay_ns = 20'000'000;
  bench.robot_devices->bus().set_faults(slow);
  Child capstep(bench.run_args());
  ASSERT_TRUE(capstep.wait_for("state: probe_servos", 10.0)) << capstep.output();
  capstep.signal(SIGTERM);
  EXPECT_EQ(capstep.wait(20.0), 3) << capstep.output();
  const std::string out = capstep.output();
  EXPECT_NE(out.find("start-up refused in check_supply: a signal arrived during start-up; stopped "
                     "before check_supply, torque was not enabled"),
            std::string::npos) << out;
  for (const auto& e : bench.robot_devices->record().torque_events())
    EXPECT_FALSE(e.on) << "servo " << e.servo << " got torque";
}

/// Runs start-up against `bench` (as `as_user`'s command prefix, e.g. another uid) and returns
/// its output after checking the exit code of a refusal.
std::string refused(const Bench& bench, const std::string& as_user = "") {
  std::string cmd = as_user + CAPSTEP_EXE;
  for (const auto& a : bench.run_args("5")) cmd += " '" + a + "'";
  test::CliResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return "";
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_EQ(r.output.find("state: standing_up"), std::string::npos) << "it went on:\n" << r.output;
  return r.output;
}

/// The bench's hardware file with `from` (a device path) replaced by `to`.
void replace_in_hardware(Bench& bench, const std::string& from, const std::string& to) {
  std::string text = test::read_text(bench.hardware);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  bench.write_hardware(text.replace(at, from.size(), to));
}

TEST(RunRealRefuses, AMissingDevicePath) {
  Bench bench("run_real_no_device");
  replace_in_hardware(bench, bench.robot_devices->servo_port(), "/dev/ttyUSB_capstep_absent");
  const std::string out = refused(bench);
  EXPECT_NE(out.find("capstep run: start-up refused in open_devices: bus emulated of " +
                     bench.hardware.string() +
                     ": serial port /dev/ttyUSB_capstep_absent: no such device (is the adapter "
                     "plugged in?"),
            std::string::npos) << out;
}

TEST(RunRealRefuses, ABusyPort) {
  Bench bench("run_real_busy");
  const int fd = open(bench.robot_devices->servo_port().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // as another capstep or a serial monitor would
  const std::string out = refused(bench);
  close(fd);
  EXPECT_NE(out.find("serial port " + bench.robot_devices->servo_port() +
                     ": busy, another process has it open (see `fuser -v"),
            std::string::npos) << out;
}

TEST(RunRealRefuses, APortWithoutPermission) {
  Bench bench("run_real_eacces");
  std::string as_user;
  if (geteuid() == 0) {
    // Root opens anything: run capstep as nobody, who is not in the pty's group (tty, mode
    // 620), as a user outside dialout is not in a USB adapter's.
    as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    fs::permissions(bench.dir, fs::perms::owner_all | fs::perms::group_read |
                                   fs::perms::group_exec | fs::perms::others_read |
                                   fs::perms::others_exec);
    const std::string can_run = as_user + "sh -c 'test -x " + CAPSTEP_EXE + " && test -r " +
                                kSource + "/models/teensize.urdf && test -r " + kSource +
                                "/config/robot.yaml && test -r " + bench.hardware.string() + "'";
    if (system(can_run.c_str()) != 0)
      GTEST_SKIP() << "root, and nobody cannot run capstep on these files (setpriv, permissions)";
  } else {
    const fs::path f = bench.dir / "ttyUSB_noperm";
    std::ofstream(f) << "x";
    fs::permissions(f, fs::perms::none);
    replace_in_hardware(bench, bench.robot_devices->servo_port(), f.string());
  }
  const std::string out = refused(bench, as_user);
  EXPECT_NE(out.find("start-up refused in open_devices: bus emulated of " + bench.hardware.string() +
                     ": serial port "),
            std::string::npos) << out;
  EXPECT_NE(out.find(": permission denied (add yourself to the dialout group"), std::string::npos)
      << out;
}

TEST(RunRealRefuses, AMissingImuSocket) {
  Bench bench("run_real_no_imu");
  replace_in_hardware(bench, bench.robot_devices->imu_socket(), "/tmp/capstep_absent_imu.sock");
  const std::string out = refused(bench);
  EXPECT_NE(out.find("start-up refused in open_devices: imu of " + bench.hardware.string() +
                     ": CAN unix socket /tmp/capstep_absent_imu.sock"),
            std::string::npos) << out;
  EXPECT_NE(out.find("start the emulator first"), std::string::npos) << out;
}

TEST(RunRealRefuses, AMissingCanInterface) {
  Bench bench("run_real_no_can");
  replace_in_hardware(bench, "unix_socket: " + bench.robot_devices->imu_socket(),
                      "interface: capstepcan7");
  const std::string out = refused(bench);
  EXPECT_NE(out.find("start-up refused in open_devices: imu of " + bench.hardware.string() +
                     ": CAN interface capstepcan7: "),
            std::string::npos) << out;
}

TEST(RunRealRefuses, AServoOfTheWrongModel) {
  sim::EmulatedRobotOptions o;
  const std::uint8_t id = robot().joint(robot().joint_index("left_hip_pitch")).servo.ids[0];
  o.edit_servos = [id](std::vector<sim::EmulatedServoConfig>& s) {
    for (auto& e : s)
      if (e.id == id) e.model_number = 1020;  // an XM430-W350 where an MX-106 belongs
  };
  Bench bench("run_real_wrong_model", o);
  const std::string out = refused(bench);
  EXPECT_NE(out.find("start-up refused in probe_servos: bus emulated (" +
                     bench.robot_devices->servo_port() + ", 4000000 baud): joint left_hip_pitch servo ID " +
                     std::to_string(id) +
                     " is model 1020 (XM430-W350), config/robot.yaml gives the joint model 321 "
                     "(MX-106(2.0)); fix the joint's `model:`"),
            std::string::npos) << out;
}

TEST(RunRealRefuses, AMissingServo) {
  Bench bench("run_real_missing_servo");
  const std::uint8_t id = robot().joint(robot().joint_index("right_knee")).servo.ids[1];
  bench.robot_devices->bus().remove_servo(id);
  const std::string out = refused(bench);
  EXPECT_NE(out.find("start-up refused in probe_servos: bus emulated (" +
                     bench.robot_devices->servo_port() + ", 4000000 baud): joint right_knee servo ID " +
                     std::to_string(id) + " did not answer a ping; check the servo's power"),
            std::string::npos) << out;
}

TEST(RunRealRefuses, ALowSupplyVoltage) {
  Bench bench("run_real_low_voltage");
  bench.robot_devices->record().set_voltage_override(10.2);
  const std::string out = refused(bench);
  EXPECT_NE(out.find("start-up refused in check_supply: bus emulated ("), std::string::npos) << out;
  EXPECT_NE(out.find("reads a supply of 10.2 V, below supply.minimum_v 10.5 V of " +
                     bench.hardware.string() + "; charge or change the battery"),
            std::string::npos) << out;
}

TEST(RunRealRefuses, AHotServo) {
  Bench bench("run_real_hot");
  bench.robot_devices->record().set_temperature_override(74.0);
  const std::string out = refused(bench);
  EXPECT_NE(out.find("is at 74 C, above temperature_limit_c 70 C of " + bench.hardware.string() +
                     "; let the servos cool"),
            std::string::npos) << out;
}

TEST(RunRealRefuses, WithoutAHardwareFile) {
  const test::CliResult r = test::run_capstep("run --hw real --duration 1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--hw real needs --hardware FILE (start from "), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace capstep
