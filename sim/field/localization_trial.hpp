#pragma once
/// One localization trial: the kinematic walker walks from a random pose for `duration_s`, the
/// simulated perception and compass observe at the camera's frame rate, and the particle filter
/// (started with no knowledge: particles uniform over the field) updates from them. A kidnapped
/// trial moves the robot to another random pose at `kidnap_at_s` without telling the filter.
/// The walk, the detections and the compass readings depend on the trial's seed only, so every
/// filter variant (association, compass on or off) sees the same trial.
///
/// Judged per frame against the true pose: correct = within position_tolerance_m and
/// heading_tolerance_rad; mirrored = the same against the mirrored pose (-x, -y, theta + pi), the
/// symmetric field's wrong hypothesis. Convergence time: the first frame from which the estimate
/// stays correct to the end (after the kidnap, for kidnapped trials; measured from the kidnap).
#include <cstdint>
#include <vector>

#include "control/localization/localization_config.hpp"
#include "control/world/field_model.hpp"
#include "sim/field/perception_config.hpp"

namespace capstep::sim {

struct TrialSpec {
  std::uint64_t seed = 1;
  double duration_s = 30.0;
  bool kidnap = false;
  double kidnap_at_s = 15.0;
  double position_tolerance_m = 0.3;
  double heading_tolerance_rad = 0.1745;
};

/// One frame's errors.
struct TrialSample {
  double t_s = 0.0;
  double position_error_m = 0.0;
  double heading_error_rad = 0.0;  ///< absolute
  bool correct = false;
  bool mirrored = false;
  std::uint32_t modes = 0;
};

struct TrialResult {
  bool correct_at_end = false;
  bool mirrored_at_end = false;
  double convergence_s = -1.0;  ///< -1: did not converge (or not to the true pose)
  double final_position_error_m = 0.0;
  double final_heading_error_rad = 0.0;
  std::vector<TrialSample> samples;  ///< one per frame
};

/// Runs one trial with the filter configured by `localization` (its association and compass use
/// as given).
TrialResult run_localization_trial(const control::FieldModel& field,
                                   const control::LocalizationConfig& localization,
                                   const PerceptionConfig& perception, const TrialSpec& spec);

}  // namespace capstep::sim
