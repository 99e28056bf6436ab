#include "sim/stand_run.hpp"

#include "rt/clock.hpp"
#include "sim/simulated_hardware.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <memory>

namespace capstep::sim {
namespace {

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

StandSummary run_stand(Simulation& sim, const StandOptions& options) {
  sim.reset(sim.config().seed);
  SimulatedHardwareOptions hw_options;
  hw_options.pacing = options.real_time ? Pacing::real_time : Pacing::lockstep;
  hw_options.control_period_s = options.control_period_s;
  SimulatedHardware hw(sim, hw_options);
  hw.configure();
  hw.activate();

  const auto& robot = sim.world().robot();
  ActuatorCommand cmd{};
  cmd.joint_count = static_cast<std::uint32_t>(sim.joint_count());
  cmd.torque_enable = true;
  for (std::size_t j = 0; j < sim.joint_count(); ++j) {
    cmd.q_goal_rad[j] = robot.standing_q_rad.empty() ? 0.0 : robot.standing_q_rad[j];
    cmd.stiffness[j] = 1.0;
  }
  std::unique_ptr<SteppingInPlace> pattern;
  if (options.step_in_place) pattern = std::make_unique<SteppingInPlace>(robot, options.stepping);
  SensorFrame frame{};
  StandSummary s;
  const auto cycles =
      static_cast<long>(std::llround(options.duration_s / options.control_period_s));
  const auto settle = static_cast<long>(std::llround(options.settle_s / options.control_period_s));
  Eigen::Matrix3d R_settled = Eigen::Matrix3d::Identity();
  const std::int64_t t0 = rt::monotonic_now_ns();
  const auto period_ns = static_cast<std::int64_t>(std::llround(options.control_period_s * 1e9));
  for (long k = 0; k < cycles; ++k) {
    const std::int64_t deadline = t0 + (k + 1) * period_ns;
    if (options.real_time) {
      const timespec wake = rt::to_timespec(t0 + k * period_ns);
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    }
    hw.read(frame, options.real_time ? deadline : INT64_MAX);
    if (pattern) pattern->command(static_cast<double>(k) * options.control_period_s, cmd);
    hw.write(cmd, options.real_time ? deadline : INT64_MAX);
    const GroundTruth g = sim.ground_truth();
    if (k + 1 == std::min(settle, cycles)) {
      s.com_settled = g.com_in_world;
      s.tilt_settled_rad = g.trunk_tilt_rad;
      R_settled = g.X_world_trunk.linear();
    }
    s.max_tilt_rad = std::max(s.max_tilt_rad, g.trunk_tilt_rad);
    if (g.fall != FallReason::none && !s.fell) {
      s.fell = true;
      s.fall = g.fall;
      s.fall_time_s = g.time_s;
    }
  }
  if (options.real_time) {  // run physics up to the end of the last period
    const timespec wake = rt::to_timespec(t0 + cycles * period_ns);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    hw.read(frame, INT64_MAX);
  }
  s.wall_time_s = static_cast<double>(rt::monotonic_now_ns() - t0) * 1e-9;
  s.lag_events = hw.lag_events();
  hw.deactivate();
  const GroundTruth g = sim.ground_truth();
  s.sim_time_s = g.time_s;
  s.real_time_factor = s.wall_time_s > 0.0 ? s.sim_time_s / s.wall_time_s : 0.0;
  s.com_end = g.com_in_world;
  s.com_drift_m = (s.com_end - s.com_settled).norm();
  const Eigen::Matrix3d& R = g.X_world_trunk.linear();
  s.tilt_drift_rad = std::acos(std::clamp(R.col(2).dot(R_settled.col(2)), -1.0, 1.0));
  double dyaw = yaw_of(R) - yaw_of(R_settled);
  dyaw = std::remainder(dyaw, 2.0 * 3.141592653589793);
  s.yaw_drift_rad = std::abs(dyaw);
  s.foot_points_end = g.contacts.foot_points;
  s.other_points_end = g.contacts.other_points;
  return s;
}

}  // namespace capstep::sim
