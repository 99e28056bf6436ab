#pragma once
/// Identification of the lateral gait parameters as the paper describes it ("Lateral Gait
/// Control"): run periodic open-loop stepping, then average the measured CoM locations at the step
/// apex (-> alpha) and at the moment of support exchange (-> delta).
///
/// Per cycle feed the mirrored CoM state (ym, ydm) = l (y, ydot) in the current support frame;
/// call support_exchanged() in the cycle whose observation was the last one in the old frame.
///  - apex of a step: the first sample with ydm >= 0 after ydm < 0, linearly interpolated;
///  - exchange: the last sample before the exchange (distance from the foot being left, delta_out)
///    and the first sample after it (distance from the new support foot, delta_in);
///    delta = (mean delta_out + mean delta_in) / 2; the two agree for a left/right-symmetric gait.
/// The first `skip_steps` steps are ignored (the oscillation builds up). Welford running means;
/// observe/support_exchanged are noexcept and allocation-free.
#include <cstdint>

namespace capstep::control {

/// Running mean and standard deviation.
struct RunningStats {
  std::uint64_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x) noexcept;
  double stddev() const noexcept;  ///< sample standard deviation, 0 for n < 2
};

struct AlphaDeltaEstimate {
  double alpha = 0.0;  ///< [m] mean apex distance
  double delta = 0.0;  ///< [m] mean exchange location
  RunningStats apex, delta_out, delta_in, step_time;
};

class AlphaDeltaIdentifier {
 public:
  explicit AlphaDeltaIdentifier(int skip_steps = 4) noexcept : skip_steps_(skip_steps) {}

  /// One cycle's mirrored CoM state and the time [s].
  void observe(double ym, double ydm, double time) noexcept;
  /// The support exchanged after the last observe().
  void support_exchanged() noexcept;

  AlphaDeltaEstimate estimate() const noexcept;
  std::uint64_t steps() const noexcept { return steps_; }

 private:
  int skip_steps_;
  std::uint64_t steps_ = 0;
  bool have_prev_ = false, apex_seen_ = false, first_after_exchange_ = false;
  double prev_y_ = 0.0, prev_ydot_ = 0.0, last_time_ = 0.0, step_start_ = 0.0;
  RunningStats apex_, out_, in_, step_time_;
};

}  // namespace capstep::control
