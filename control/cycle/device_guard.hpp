#pragma once
/// Device faults while running, judged once per cycle from the SensorFrame the drivers filled:
///   - a servo silent (stale or missing) for longer than faults.joint_silent_stop_s: stop walking
///     and stand; its last value is held (and flagged) by the driver until then. Clears when it
///     answers again.
///   - a servo reporting a hardware error (status hardware_error or nonzero error bits; the input
///     voltage bit alone is left to the supply check below): stop and stand; latched until
///     clear_hardware_errors() is called and the servo no longer reports it.
///   - the IMU silent (no valid fresh sample) for longer than faults.imu_silent_stop_s: stop at
///     once, so a stale attitude never drives the capture step. Clears with a fresh sample.
///   - the supply (median of the answering servos' voltages) below faults.supply_stop_v for
///     faults.supply_debounce_s: stop and stand until it is back above supply_warn_v; below
///     supply_warn_v: a warning.
///   - a servo above faults.temperature_warn_c: a warning (the thermal guard stops the walk).
/// The fault reported is the first of these that holds, with the joint it concerns.
/// update() is a loop function: noexcept, allocation-free.
#include <array>
#include <cstdint>

#include "control/model/robot_config.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

enum class DeviceFault : std::uint8_t {
  none = 0,
  joint_silent,          ///< a servo has not answered for joint_silent_stop_s
  joint_hardware_error,  ///< a servo reported a hardware error (latched)
  imu_silent,            ///< no fresh IMU sample for imu_silent_stop_s
  supply_low,            ///< the supply is below supply_stop_v
};

const char* to_string(DeviceFault f) noexcept;

class DeviceGuard {
 public:
  explicit DeviceGuard(const FaultParams& params) noexcept : p_(params) {}

  /// Judges this cycle's frame; `period_s` converts the drivers' age counts into seconds.
  void update(const SensorFrame& frame, double period_s) noexcept;
  /// Releases the latched hardware errors; a servo that still reports one latches again.
  void clear_hardware_errors() noexcept;

  DeviceFault fault() const noexcept { return fault_; }
  bool stop_walking() const noexcept { return fault_ != DeviceFault::none; }
  /// Joint index of a joint fault (-1 otherwise).
  int fault_joint() const noexcept { return fault_joint_; }
  bool supply_warning() const noexcept { return supply_warning_; }
  bool temperature_warning() const noexcept { return temperature_warning_; }
  double supply_v() const noexcept { return supply_v_; }  ///< median of the answering servos
  std::uint64_t faults_seen() const noexcept { return faults_seen_; }  ///< fault onsets counted

 private:
  FaultParams p_;
  std::array<bool, kMaxJoints> error_latched_{};
  DeviceFault fault_ = DeviceFault::none;
  int fault_joint_ = -1;
  bool supply_warning_ = false, temperature_warning_ = false;
  double supply_warn_for_s_ = 0.0;  // [s] below supply_warn_v without a break
  bool supply_low_ = false;
  double supply_low_for_s_ = 0.0;
  double supply_v_ = 0.0;
  std::uint64_t faults_seen_ = 0;
};

}  // namespace capstep::control
