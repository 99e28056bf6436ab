#pragma once
/// Hardware-in-the-loop: the real drivers (Dynamixel bus master over a serial port, SocketCAN IMU)
/// against device emulators backed by the ODE world, all in one process: the servo bus on a pty,
/// the IMU on one end of a socketpair(AF_UNIX, SOCK_SEQPACKET) standing in for a CAN socket.
#include <atomic>
#include <memory>
#include <string>

#include "control/model/robot_model.hpp"
#include "drivers/hardware_interface.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"
#include "sim/sim_config.hpp"

namespace capstep::tools {

struct HilOptions {
  std::uint32_t baud = 4'000'000;
  bool model_wire_time = false;  ///< emulator sends at the baud rate plus the return delay
  sim::DxlFaults faults;         ///< dropped / corrupted / delayed status packets
  double imu_rate_hz = 1000.0;
  double imu_drop_frame = 0.0;
  /// SCHED_FIFO priorities of the simulated world's threads, below the control loop's (80 by
  /// default): the device emulators answer promptly on a busy machine, the physics keeps real
  /// time, and neither can delay the loop. 0 = normal scheduling.
  int emulator_priority = 70;
  int physics_priority = 60;
  /// CPU of the servo bus emulator's thread (-1: not pinned). Give it the loop's CPU: the
  /// loop blocks right after writing each request, so the emulator runs at once, with no
  /// cross-CPU wake-up (measured: up to 2.5 ms on a loaded 2-core machine; docs/drivers.md).
  int emulator_cpu = -1;
  /// The servo bus line: a pty (the kernel's tty layer, as a USB adapter goes through) or the
  /// emulator's socketpair (same bytes and driver code, without the tty layer's worker thread).
  sim::DxlTransport servo_transport = sim::DxlTransport::socket;
  /// Keep per-read timestamps of both ends of the servo bus (preallocated rings, nothing
  /// written until write_io_trace()): `capstep run --io-trace FILE`.
  bool io_trace = false;
};

class HilRig {
 public:
  /// Starts the ODE world, the emulators and opens the real drivers on them (configure + activate
  /// of the returned hardware are done here). Throws with a clear message on any failure.
  HilRig(const control::RobotModel& model, const sim::SimConfig& sim_config,
         const HilOptions& options);
  ~HilRig();
  HilRig(const HilRig&) = delete;
  HilRig& operator=(const HilRig&) = delete;

  HardwareInterface& hardware() noexcept;
  const std::string& servo_port() const noexcept;
  /// Falls of the world behind the devices (it resets the robot to standing itself): give it to
  /// the robot process (RobotProcessOptions::world_falls) so the controller restarts too.
  const std::atomic<std::uint64_t>& world_falls() const noexcept;
  /// Every fault the drivers and the emulators counted, for the run summary.
  void print_counters() const;
  /// With HilOptions::io_trace: stops the servo bus emulator, joins both ends' records, writes
  /// them as CSV to `path` and prints where the timeouts came from. Call after the loop ended.
  /// Throws when the file cannot be written.
  void write_io_trace(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capstep::tools
