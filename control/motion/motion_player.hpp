#pragma once
/// Plays a keyframe Motion (control/motion/motion.hpp) in the loop: each keyframe is a rest-to-rest
/// move of every joint from its current goal to the keyframe's goal on its own trapezoid
/// (control/motion/trapezoid.hpp) within the joint's velocity and acceleration bounds, all joints
/// arriving together after T = max(duration_s, max_j fastest_time_j), then a hold of hold_s.
/// A keyframe's stiffness applies from its start. Joints the keyframe does not set keep their
/// goal and stiffness.
///
/// Since every segment starts and ends at rest and each joint's profile has |q''| <= a_j and
/// |q'| <= v_j, the sampled goals never exceed a bound, across keyframes too (property test in
/// tests/control/motion/motion_player_test.cpp).
/// start() and step() are loop functions: noexcept, allocation-free, no text; the motion must
/// outlive the playback.
#include <array>
#include <cstddef>

#include "control/motion/motion.hpp"
#include "control/motion/trapezoid.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

class MotionPlayer {
 public:
  using Pose = std::array<double, kMaxJoints>;

  /// Starts `motion` from the goals `q_start_rad` and the stiffness scales `stiffness_start`
  /// (typically the last command sent, or the measured posture with full stiffness).
  void start(const Motion& motion, const Pose& q_start_rad, const Pose& stiffness_start) noexcept;
  /// Advances by `dt_s` and writes the goals, stiffness and torque_enable of joints 0..dof-1 into
  /// `out` (other fields untouched). After the end it holds the last keyframe. Returns playing().
  bool step(double dt_s, ActuatorCommand& out) noexcept;
  /// Stops at once, holding the current goals.
  void stop() noexcept { playing_ = false; }

  bool playing() const noexcept { return playing_; }
  /// The keyframe being played (its index), or the number of keyframes once finished.
  std::size_t keyframe() const noexcept { return index_; }
  double elapsed_s() const noexcept { return elapsed_s_; }
  const Pose& goal() const noexcept { return q_; }
  const Motion* motion() const noexcept { return motion_; }

 private:
  /// Plans keyframe index_ from the current goals.
  void begin_keyframe() noexcept;

  const Motion* motion_ = nullptr;
  std::size_t index_ = 0;
  bool playing_ = false;
  double t_s_ = 0.0;        // time into the current keyframe (move then hold)
  double move_s_ = 0.0;     // the current keyframe's move time T
  double elapsed_s_ = 0.0;  // since start()
  Pose q_{}, stiffness_{};
  Pose from_{}, sign_{};  // the segment's start and direction per joint
  std::array<Trapezoid, kMaxJoints> profile_{};
};

}  // namespace capstep::control
