#pragma once
/// The demo behaviour of `capstep run`: stand, then step; in demo mode push the
/// robot sideways at random. It owns the robot's mode (standing or walking) and
/// decides from what the loop reports (its latest state); the behaviour thread
/// (tools/process/behavior_thread.hpp) carries the decisions to the loop
/// through its lock-free channels. The first behaviour of the layer the soccer
/// behaviours will join.
///
/// update() is deterministic for a seed and allocation-free, but meant for a
/// behaviour thread, not the loop.
#include <cstdint>
#include <random>

namespace capstep::control {

/// The robot's mode as a behaviour commands it.
enum class RobotMode : std::uint8_t { stand = 0, walk = 1 };

struct DemoBehaviorConfig {
  double stand_s = 1.0; ///< standing once the controller runs, before stepping
  bool walk = true;     ///< step after stand_s (else keep standing)
  bool pushes =
      false; ///< random lateral pushes while walking (a simulation's demo)
  double push_interval_min_s = 3.0, push_interval_max_s = 5.0;
  double max_impulse_n_s = 9.0; ///< impulses uniform in [-max, max] N s
  double first_push_delay_s =
      3.0; ///< after the walk starts, before the first interval
  std::uint64_t seed = 1;
};

/// What the behaviour reads of the loop's state.
struct DemoBehaviorInput {
  double now_s = 0.0; ///< the behaviour's clock
  bool controller_running =
      true; ///< the loop's controller runs (not starting up or stopping)
};

/// What the behaviour decided this update.
struct DemoBehaviorOutput {
  RobotMode mode = RobotMode::stand;
  bool push = false; ///< send a push of `impulse_n_s` now
  double impulse_n_s = 0.0;
};

class DemoBehavior {
public:
  explicit DemoBehavior(const DemoBehaviorConfig &config);
  /// The decision at `in.now_s` (non-decreasing over calls).
  DemoBehaviorOutput update(const DemoBehaviorInput &in) noexcept;
  RobotMode mode() const noexcept { return mode_; }

private:
  DemoBehaviorConfig config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> gap_, impulse_;
  RobotMode mode_ = RobotMode::stand;
  double running_since_s_ = -1.0;
  double next_push_s_ = -1.0;
};

} // namespace capstep::control
