#pragma once
/// The robot's devices for `capstep run --hw real`, from the hardware file: the start-up states
/// before the loop (startup_state.hpp) run in the constructor: open every serial port and the
/// CAN IMU, ping and identify every servo, check supply voltage and temperature, write the
/// control-table items, then goals = present positions and torque on. What it builds on the file's
/// device paths is what `--hw hil` builds on its emulators, so a test that serves emulators on a
/// pty and a unix socket and writes a hardware file pointing at them runs this very path.
/// Knows nothing of the simulator.
#include <functional>
#include <memory>

#include "control/actuation/actuation_config.hpp"
#include "control/model/robot_model.hpp"
#include "drivers/hardware_interface.hpp"
#include "tools/process/hardware_config.hpp"
#include "tools/process/startup_state.hpp"

namespace capstep::tools {

class RealRig {
 public:
  /// Called as each start-up state begins (the command prints it).
  using StateReport = std::function<void(RobotState, const std::string& detail)>;

  /// Runs start-up to torque on; throws StartupError (one line: device, fix) when it refuses.
  RealRig(const control::RobotModel& model, const control::ActuationConfig& actuation,
          const HardwareConfig& hw, const StateReport& report);
  ~RealRig();
  RealRig(const RealRig&) = delete;
  RealRig& operator=(const RealRig&) = delete;

  /// Configured and activated (torque on, holding where the robot is).
  HardwareInterface& hardware() noexcept;
  /// Wire time of one cycle's traffic (goal write + present read of every servo, with the return
  /// delays) on the busiest bus (s): the buses are read at once. On real wires a cycle shorter
  /// than this cuts reads at the deadline.
  double wire_time_per_cycle_s() const noexcept;
  /// Every fault the drivers counted, for the run summary.
  void print_counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capstep::tools
