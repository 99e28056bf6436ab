#pragma once
/// The words of `capstep run`'s status line, from a cycle's flags
/// (control::CycleFlags) and the lifecycle state. Used by the status thread
/// (they build strings: not for the loop).
#include <cstdint>
#include <string>

#include "tools/process/startup_state.hpp"

namespace capstep::tools {

/// What the robot does: the lifecycle's state while it is not running the
/// controller, else "stepping", "device hold" (the device guard stopped the
/// walk), "cooling" (the thermal guard did) or "standing".
const char *activity_text(RobotState state, std::uint16_t flags) noexcept;

/// The device guard's faults and warnings in a cycle, comma-separated, "none"
/// without any: "device hold" (kCycleDeviceHold: a silent servo or IMU, a
/// servo's hardware error or a low supply stopped the walk), "supply low"
/// (kCycleSupplyWarning), "servo hot" (kCycleTemperatureWarning). A single
/// stale reading is not named: at 1 kHz the 400 Hz IMU is stale in most cycles,
/// and the guard turns a lasting silence into the hold.
std::string fault_text(std::uint16_t flags);

} // namespace capstep::tools
