#include "control/cycle/device_guard.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {

const char* to_string(DeviceFault f) noexcept {
  switch (f) {
    case DeviceFault::none:
      return "none";
    case DeviceFault::joint_silent:
      return "servo silent";
    case DeviceFault::joint_hardware_error:
      return "servo hardware error";
    case DeviceFault::imu_silent:
      return "IMU silent";
    case DeviceFault::supply_low:
      return "supply low";
  }
  return "?";
}

namespace {
// Dynamixel Hardware Error Status (addr 70) bit 0: the input voltage is outside the servo's
// limits. It is a flag, not a shutdown cause, and says the same of every servo on the bus: the
// supply monitor judges it (a walking robot's current peaks sag the bus for milliseconds).
constexpr std::uint8_t kInputVoltageErrorBit = 1U << 0;
}  // namespace

void DeviceGuard::clear_hardware_errors() noexcept { error_latched_.fill(false); }

void DeviceGuard::update(const SensorFrame& frame, double period_s) noexcept {
  const std::size_t n = std::min<std::size_t>(frame.joint_count, kMaxJoints);
  const double dt = std::isfinite(period_s) && period_s > 0.0 ? period_s : 0.0;
  int silent = -1, error = -1;
  bool hot = false;
  std::array<double, kMaxJoints> volts{};
  std::size_t n_volts = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const JointStatus st = frame.status[j];
    const std::uint8_t bits = frame.hardware_error_bits[j];
    const bool voltage_only = bits == kInputVoltageErrorBit;
    if ((st == JointStatus::hardware_error && !voltage_only) ||
        (bits & static_cast<std::uint8_t>(~kInputVoltageErrorBit)) != 0)
      error_latched_[j] = true;
    if (error_latched_[j] && error < 0) error = static_cast<int>(j);
    const double silent_s = static_cast<double>(frame.age_cycles[j]) * dt;
    if ((st == JointStatus::missing || (st == JointStatus::stale && silent_s > p_.joint_silent_stop_s)) &&
        silent < 0)
      silent = static_cast<int>(j);
    if (st == JointStatus::ok) {
      if (frame.temperature_c[j] > p_.temperature_warn_c) hot = true;
      if (std::isfinite(frame.voltage_v[j]) && frame.voltage_v[j] > 0.0)
        volts[n_volts++] = frame.voltage_v[j];
    }
  }
  // The supply: the median of the servos that answered (one bad reading does not stop a walk).
  if (n_volts > 0) {
    const auto mid = volts.begin() + static_cast<std::ptrdiff_t>(n_volts / 2);
    std::nth_element(volts.begin(), mid, volts.begin() + static_cast<std::ptrdiff_t>(n_volts));
    supply_v_ = *mid;
    // A warning too must outlast a walking robot's current peaks, which sag the bus below the
    // warning level for a moment at every start (the status line would flicker otherwise).
    supply_warn_for_s_ = supply_v_ < p_.supply_warn_v ? supply_warn_for_s_ + dt : 0.0;
    supply_warning_ = supply_warn_for_s_ >= p_.supply_debounce_s;
    if (supply_v_ < p_.supply_stop_v) {
      supply_low_for_s_ += dt;
      if (supply_low_for_s_ >= p_.supply_debounce_s) supply_low_ = true;
    } else {
      supply_low_for_s_ = 0.0;
      if (supply_v_ >= p_.supply_warn_v) supply_low_ = false;  // back above the warning level
    }
  }
  temperature_warning_ = hot;
  const ImuSample& imu = frame.imu;
  const bool imu_silent =
      !imu.valid || static_cast<double>(imu.age_cycles) * dt > p_.imu_silent_stop_s;

  DeviceFault f = DeviceFault::none;
  int joint = -1;
  if (silent >= 0) {
    f = DeviceFault::joint_silent;
    joint = silent;
  } else if (error >= 0) {
    f = DeviceFault::joint_hardware_error;
    joint = error;
  } else if (imu_silent) {
    f = DeviceFault::imu_silent;
  } else if (supply_low_) {
    f = DeviceFault::supply_low;
  }
  if (f != DeviceFault::none && fault_ == DeviceFault::none) ++faults_seen_;
  fault_ = f;
  fault_joint_ = joint;
}

}  // namespace capstep::control
