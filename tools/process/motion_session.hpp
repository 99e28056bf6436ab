#pragma once
/// A keyframe motion played on hardware through the robot process's drivers
/// (`capstep motion play --hw hil|real`): a periodic loop reads the devices,
/// steps a control::MotionPlayer started from the first measured posture (so
/// the first keyframe moves off the present positions within the motion's
/// bounds, however the robot was standing or lying), writes the goals, then
/// holds the last keyframe for the settle time. Torque stays on: the caller
/// deactivates the hardware. What the devices reported is gathered on the way.
/// The loop body allocates nothing (counted).
#include <cstdint>

#include "control/motion/motion.hpp"
#include "drivers/hardware_interface.hpp"
#include "rt/periodic_loop.hpp"

namespace capstep::tools {

struct MotionSessionResult {
  double played_s =
      0.0; ///< until the player finished (without the settle time)
  std::uint64_t cycles = 0, overruns = 0, allocations_after_warmup = 0;
  /// The largest |goal - measured| at the end of the settle time, and its
  /// joint.
  double final_error_rad = 0.0;
  int final_error_joint = -1;
  double peak_current_a =
      0.0; ///< the largest |present current| read, and its joint
  int peak_current_joint = -1;
  std::uint64_t stale_reads =
      0; ///< joint readings that were not fresh (sum over cycles)
  bool completed =
      false; ///< played to the end and settled (not stopped by a signal)
};

/// Plays `motion` on `hw` (configured and activated) at `loop.period_ns`.
/// Blocks until done or a stop signal (with loop.stop_on_signal).
MotionSessionResult play_motion_on_hardware(HardwareInterface &hw,
                                            const control::Motion &motion,
                                            const rt::LoopOptions &loop,
                                            double settle_s);

} // namespace capstep::tools
