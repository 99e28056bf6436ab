// `capstep emulate-devices`: the robot's devices emulated for `capstep run --hw real` (the ODE
// world behind a Dynamixel bus on a pty and the CAN IMU on a unix socket, sim/hil/emulated_robot)
// and a hardware file pointing at them, so the real start-up and shutdown can be run by hand:
//   capstep emulate-devices --hardware-out /tmp/emulated.yaml &
//   capstep run --hw real --hardware /tmp/emulated.yaml
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "control/model/robot_model.hpp"
#include "rt/stop_signal.hpp"
#include "sim/hil/emulated_robot.hpp"
#include "sim/sim_config.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

using namespace capstep;

struct EmulateArgs {
  tools::RobotFiles files;
  std::string hardware_template = tools::data_file("config/hardware.yaml");
  std::string hardware_out = "/tmp/capstep_emulated_hardware.yaml";
  std::string imu_socket = "/tmp/capstep_emulated_imu.sock";
  std::uint32_t baud = 4'000'000;
  std::size_t buses = 1;
  double seconds = 0.0;
  bool wire_time = false;
  int priority = 0;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the hardware template");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void run(const EmulateArgs& a) {
  const control::RobotModel model = control::RobotModel::load(a.files.urdf, a.files.robot_config);
  const sim::SimConfig sim_config = sim::load_sim_config(a.files.sim_config);
  sim::EmulatedRobotOptions o;
  o.baud = a.baud;
  o.buses = a.buses;
  o.imu_socket = a.imu_socket;
  o.model_wire_time = a.wire_time;
  o.emulator_priority = a.priority;
  o.physics_priority = a.priority > 1 ? a.priority - 1 : 0;
  sim::EmulatedRobot robot(model, sim_config, o);
  {
    std::ofstream out(a.hardware_out);
    out << robot.hardware_yaml(model, read_all(a.hardware_template));
    if (!out) throw std::runtime_error(a.hardware_out + ": cannot write the hardware file");
  }
  std::string ports;
  for (std::size_t b = 0; b < robot.bus_count(); ++b)
    ports += (b ? ", " : "") + robot.servo_port(b);
  std::printf("capstep emulate-devices: servos on %s, IMU on %s; hardware file %s\n"
              "  run: capstep run --hw real --hardware %s\n  Ctrl-C stops\n",
              ports.c_str(), robot.imu_socket().c_str(), a.hardware_out.c_str(),
              a.hardware_out.c_str());
  std::fflush(stdout);
  rt::install_stop_signal_handlers();
  const auto t0 = std::chrono::steady_clock::now();
  while (!rt::stop_signal_received() &&
         (a.seconds <= 0.0 ||
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < a.seconds))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::size_t on = 0, off = 0;
  for (const auto& e : robot.record().torque_events()) (e.on ? on : off) += 1;
  std::printf("capstep emulate-devices: %llu IMU connection(s), %zu torque-on and %zu torque-off "
              "writes to the servos, %llu world falls\n",
              static_cast<unsigned long long>(robot.imu_connections()), on, off,
              static_cast<unsigned long long>(robot.world().falls()));
}

const tools::CommandRegistration kEmulate{[](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "emulate-devices",
      "Serve the robot's servos (pty) and IMU (unix socket) on the ODE world, and write a "
      "hardware file for `capstep run --hw real` pointing at them");
  auto a = std::make_shared<EmulateArgs>();
  cmd->add_option("--hardware-out", a->hardware_out, "The hardware file to write")
      ->capture_default_str();
  cmd->add_option("--hardware-template", a->hardware_template,
                  "Limits, servo setup and poses from this hardware file")
      ->capture_default_str();
  cmd->add_option("--imu-socket", a->imu_socket, "Unix socket path of the IMU")
      ->capture_default_str();
  cmd->add_option("--baud", a->baud, "The servos' baud rate")->capture_default_str();
  cmd->add_option("--buses", a->buses, "Servo buses (one pty each; the joints split in order)")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  cmd->add_flag("--wire-time", a->wire_time,
               "The servos answer at the baud rate's byte time, as on a wire (a pty is instant)");
  cmd->add_option("--priority", a->priority,
                  "SCHED_FIFO priority of the emulators (the world one below); 0: normal")
      ->check(CLI::Range(0, 99));
  cmd->add_option("--seconds", a->seconds, "Serve this long (0: until Ctrl-C)")
      ->capture_default_str();
  tools::add_robot_file_options(cmd, a->files);
  cmd->callback([a] { run(*a); });
}};

}  // namespace
