#pragma once
/// Loop -> logger: the robot's joint, servo, attitude and CoM state at the telemetry rate (a
/// fraction of the loop rate, kTelemetrySampleHz), beside the per-cycle CycleRecord. Trivially
/// copyable with fixed capacity (kMaxJoints), so it travels through an SPSC ring by value; floats
/// halve its size (~1 kB) and keep more precision than the devices deliver.
#include <array>
#include <cstdint>
#include <type_traits>

#include "control/cycle/robot_cycle.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::telemetry {

/// Joint states, attitude and CoM: 100 Hz (20 joints: ~120 kB/s of /joint_states JSON before
/// compression); the servos' temperatures and voltages every kServoEvery-th sample (10 Hz).
inline constexpr double kTelemetrySampleHz = 100.0;
inline constexpr int kServoEvery = 10;

struct TelemetrySample {
  std::int64_t stamp_ns = 0;  ///< the sensor frame's time (as CycleRecord::t_s)
  std::uint64_t cycle = 0;
  std::uint32_t joint_count = 0;
  std::int8_t support_sign = 1;  ///< +1 right support, -1 left
  std::array<float, kMaxJoints> q_rad{}, dq_rad_s{}, current_a{}, q_goal_rad{}, stiffness{};
  std::array<float, kMaxJoints> temperature_c{}, voltage_v{};
  std::array<std::uint8_t, kMaxJoints> status{};  ///< JointStatus
  std::array<std::uint8_t, kMaxJoints> hardware_error_bits{};
  std::array<float, 4> q_world_trunk_wxyz{1.0F, 0.0F, 0.0F, 0.0F};  ///< estimated attitude
  std::array<float, 3> omega_trunk_in_trunk_rad_s{};
  std::array<float, 3> com_in_support_m{}, com_vel_in_support_m_s{}, trunk_in_support_m{};
};

static_assert(std::is_trivially_copyable_v<TelemetrySample>,
              "TelemetrySample travels through an SPSC ring");

/// Fills `out` from this cycle's frame, command and estimates. Loop function: noexcept, no
/// allocation.
void fill_telemetry_sample(const SensorFrame& frame, const ActuatorCommand& command,
                           const control::RobotCycle& cycle, std::uint64_t cycle_index,
                           TelemetrySample& out) noexcept;

}  // namespace capstep::telemetry
