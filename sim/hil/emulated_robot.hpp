#pragma once
/// The robot's devices emulated for `capstep run --hw real`: the ODE world (OdeDeviceWorld)
/// behind a Dynamixel bus emulator on a pty and the CAN IMU emulator on a listening unix socket
/// (SOCK_SEQPACKET, one struct can_frame per record), with every servo write recorded
/// (RecordingServoBackend). Unlike `--hw hil` nothing is shared with the process under test but
/// the device paths: it opens the pty and connects to the socket as it would open /dev/ttyUSB0
/// and can0, from the hardware file hardware_yaml() writes. `capstep emulate-devices` serves
/// one by hand; the end-to-end tests serve one in-process.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "control/model/robot_model.hpp"
#include "sim/emulators/can_imu_emulator.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"
#include "sim/hil/ode_device_world.hpp"
#include "sim/hil/recording_servo_backend.hpp"
#include "sim/sim_config.hpp"

namespace capstep::sim {

struct EmulatedRobotOptions {
  std::uint32_t baud = 4'000'000;  ///< the servos' baud rate (a pty carries any)
  /// Servo buses, each on its own pty: the model's joints in their order, split into this many
  /// runs of (nearly) equal length, as a robot has one bus per limb.
  std::size_t buses = 1;
  std::string imu_socket;          ///< where the IMU is served (a stale socket file is replaced)
  double imu_rate_hz = 1000.0;
  int emulator_priority = 0;  ///< SCHED_FIFO of the emulators' threads (0: normal)
  /// The servos answer at the baud rate's byte time (plus their return delay), as a wire would;
  /// a pty otherwise delivers a reply at once.
  bool model_wire_time = false;
  int physics_priority = 0;
  /// Tests: change the servos before they are served (a wrong model, a missing ID).
  std::function<void(std::vector<EmulatedServoConfig>&)> edit_servos;
};

class EmulatedRobot {
 public:
  /// Starts the world, the bus emulator and the IMU socket. Throws on failure.
  EmulatedRobot(const control::RobotModel& model, const SimConfig& sim_config,
                const EmulatedRobotOptions& options);
  ~EmulatedRobot();
  EmulatedRobot(const EmulatedRobot&) = delete;
  EmulatedRobot& operator=(const EmulatedRobot&) = delete;

  std::size_t bus_count() const noexcept { return buses_.size(); }
  const std::string& servo_port(std::size_t bus = 0) const noexcept {
    return buses_[bus].emulator->slave_path();
  }
  const std::string& imu_socket() const noexcept { return options_.imu_socket; }
  OdeDeviceWorld& world() noexcept { return world_; }
  DxlBusEmulator& bus(std::size_t bus = 0) noexcept { return *buses_[bus].emulator; }
  RecordingServoBackend& record() noexcept { return record_; }
  /// Clients that connected to the IMU socket so far.
  std::uint64_t imu_connections() const noexcept { return connections_.load(); }

  /// `template_yaml` (config/hardware.yaml's text) with its servo_buses section replaced by the
  /// emulated buses ("emulated", or "emulated_0", "emulated_1", ... for several) with their
  /// joints, and its imu section by the unix socket: a hardware file for these devices that
  /// keeps the template's limits and poses.
  std::string hardware_yaml(const control::RobotModel& model, const std::string& template_yaml) const;

 private:
  void serve_imu();

  /// Servos first..first+n of the recording backend as servos 0..n-1 of one bus.
  class BusBackend;
  struct Bus {
    std::vector<std::uint32_t> joints;
    std::unique_ptr<BusBackend> backend;
    std::unique_ptr<DxlBusEmulator> emulator;
  };

  EmulatedRobotOptions options_;
  OdeDeviceWorld world_;
  RecordingServoBackend record_;
  std::vector<Bus> buses_;
  int listener_ = -1;
  int client_ = -1;
  std::unique_ptr<CanImuEmulator> imu_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> connections_{0};
  std::thread imu_thread_;
};

/// `text` with the top-level YAML section `key:` (its line and the indented or empty lines
/// after it, up to the next line at column 0) replaced by `block` (ending in a newline). Throws
/// when there is no such key.
std::string replace_yaml_section(const std::string& text, const std::string& key,
                                 const std::string& block);

}  // namespace capstep::sim
