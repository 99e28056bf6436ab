#pragma once
/// The loop's part of `capstep run --hw real` start-up and shutdown (startup_state.hpp), run in
/// the loop thread after the controller's update of each cycle, overriding its command in the
/// states that own the joints:
///   standing_up     a PoseRamp from the first measured pose to the standing pose (torque on)
///   running         the controller's command unchanged (standing and stepping)
///   finishing_step  shutdown asked while stepping: the controller steps on until the next
///                   support exchange (both feet down), then stops
///   standing        the controller stands for `stand_s`
///   sitting_down    a PoseRamp from the last goals to the crouch pose
///   torque_off      torque disabled, written for a few cycles (one lost write is not the end)
///   done            the main thread may stop the loop
/// A second signal (request_torque_off) goes to torque_off from any state.
/// Loop functions: noexcept, allocation-free, no lock; requests arrive through atomics.
#include <array>
#include <atomic>
#include <cstdint>

#include "control/cycle/robot_cycle.hpp"
#include "control/motion/pose_ramp.hpp"
#include "drivers/hardware_interface.hpp"
#include "tools/process/startup_state.hpp"

namespace capstep::tools {

struct LifecycleConfig {
  control::PoseRampLimits limits;
  std::size_t dof = 0;
  std::array<double, kMaxJoints> standing_q_rad{};
  std::array<double, kMaxJoints> crouch_q_rad{};
  double stand_s = 1.0;
  std::uint32_t torque_off_cycles = 20;  ///< torque-off writes before done
};

class Lifecycle {
 public:
  explicit Lifecycle(const LifecycleConfig& config) noexcept : config_(config) {}

  /// One cycle at time `t_s` (the frame's), after `cycle.update(frame, command)`. Loop function.
  void apply(double t_s, const SensorFrame& frame, control::RobotCycle& cycle,
             ActuatorCommand& command) noexcept;

  /// Any thread: finish, stand, sit down, torque off.
  void request_shutdown() noexcept { shutdown_.store(true, std::memory_order_relaxed); }
  /// Any thread: torque off at the next cycle.
  void request_torque_off() noexcept { torque_off_.store(true, std::memory_order_relaxed); }

  /// The loop thread's state (other threads read it through the state snapshot).
  RobotState state() const noexcept { return state_; }
  bool controller_runs() const noexcept { return state_ == RobotState::running; }
  /// The crouch/stand ramp in progress (for tests).
  const control::PoseRamp& ramp() const noexcept { return ramp_; }

 private:
  void start_ramp(double t_s, const std::array<double, kMaxJoints>& from,
                  const std::array<double, kMaxJoints>& to) noexcept;
  void hold_ramp(double t_s, ActuatorCommand& command) noexcept;

  LifecycleConfig config_;
  std::atomic<bool> shutdown_{false}, torque_off_{false};
  RobotState state_ = RobotState::standing_up;
  bool started_ = false;
  control::PoseRamp ramp_;
  double ramp_t0_s_ = 0.0;
  double stand_until_s_ = 0.0;
  std::uint32_t off_cycles_ = 0;
  std::array<double, kMaxJoints> last_goal_{};
};

}  // namespace capstep::tools
