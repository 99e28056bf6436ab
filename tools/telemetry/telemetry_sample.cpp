#include "tools/telemetry/telemetry_sample.hpp"

#include <algorithm>

namespace capstep::telemetry {
namespace {

void to_float3(const Eigen::Vector3d& v, std::array<float, 3>& out) noexcept {
  for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(v[i]);
}

}  // namespace

void fill_telemetry_sample(const SensorFrame& frame, const ActuatorCommand& command,
                           const control::RobotCycle& cycle, std::uint64_t cycle_index,
                           TelemetrySample& out) noexcept {
  out.stamp_ns = frame.stamp_ns;
  out.cycle = cycle_index;
  out.joint_count = std::min<std::uint32_t>(frame.joint_count, kMaxJoints);
  out.support_sign = cycle.record().support_sign;
  for (std::size_t j = 0; j < out.joint_count; ++j) {
    out.q_rad[j] = static_cast<float>(frame.q_rad[j]);
    out.dq_rad_s[j] = static_cast<float>(frame.dq_rad_s[j]);
    out.current_a[j] = static_cast<float>(frame.current_a[j]);
    out.temperature_c[j] = static_cast<float>(frame.temperature_c[j]);
    out.voltage_v[j] = static_cast<float>(frame.voltage_v[j]);
    out.status[j] = static_cast<std::uint8_t>(frame.status[j]);
    out.hardware_error_bits[j] = frame.hardware_error_bits[j];
    out.q_goal_rad[j] = j < command.joint_count ? static_cast<float>(command.q_goal_rad[j]) : 0.0F;
    out.stiffness[j] = j < command.joint_count ? static_cast<float>(command.stiffness[j]) : 0.0F;
  }
  const Eigen::Quaterniond& q = cycle.attitude().q_world_trunk;
  out.q_world_trunk_wxyz = {static_cast<float>(q.w()), static_cast<float>(q.x()),
                            static_cast<float>(q.y()), static_cast<float>(q.z())};
  to_float3(cycle.attitude().omega_trunk_in_trunk, out.omega_trunk_in_trunk_rad_s);
  to_float3(cycle.support().com_in_support, out.com_in_support_m);
  to_float3(cycle.support().com_vel_in_support, out.com_vel_in_support_m_s);
  to_float3(cycle.support().trunk_in_support, out.trunk_in_support_m);
}

}  // namespace capstep::telemetry
