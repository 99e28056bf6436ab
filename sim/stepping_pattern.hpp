#pragma once
/// An open-loop stepping-in-place pattern for benchmarks and smoke tests (not a walking
/// controller): the trunk sways sideways over the stance foot with hip and ankle roll, and the
/// other leg lifts by flexing hip pitch, knee and ankle pitch (foot kept parallel to the ground).
/// Lateral sway is what makes open-loop stepping reliable (docs/simulation.md).
///   sway(t) = A_roll * sin(2 pi f t),
///   lift_left/right(t) = A_knee * max(0, (+-sin(2 pi f t) - 0.4) / 0.6)  (near the sway peaks)
#include "drivers/hardware_interface.hpp"
#include "sim/robot_description.hpp"

#include <array>

namespace capstep::sim {

struct SteppingParams {
  double frequency_hz = 0.5;  ///< full left-right cycles per second (two steps)
  double roll_amplitude_rad = 0.08;
  double knee_lift_rad = 0.2;
  double ramp_s = 1.0;  ///< amplitudes fade in over this time
};

class SteppingInPlace {
 public:
  /// Takes the leg joints from the description's leg chains (hip roll, hip pitch, knee, ankle
  /// pitch, ankle roll of each); throws std::invalid_argument when it has none.
  SteppingInPlace(const RobotDescription& robot, const SteppingParams& params);
  /// The command at time t (s): standing pose plus the pattern. Loop function.
  void command(double t_s, ActuatorCommand& cmd) const noexcept;

 private:
  SteppingParams p_;
  std::array<double, kMaxJoints> standing_{};
  std::uint32_t joint_count_ = 0;
  struct Leg {
    int hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll;
  };
  std::array<Leg, 2> legs_{};
};

}  // namespace capstep::sim
