#pragma once
/// Particle-filter localization of the robot's pose (x, y, theta) on the field (paper,
/// "Perception", and Thrun, Burgard, Fox, "Probabilistic Robotics", ch. 8: MCL with low-variance
/// resampling and Augmented MCL's random injection).
///
/// One update, from a LocalizationInput:
/// 1. predict: every particle moves by the odometry increment with the linear motion model's
///    noise (control/localization/motion_model.hpp);
/// 2. correct: log w += sum over detections of log p(detection | particle) with the association
///    of each ambiguous detection chosen per particle, sampled in proportion to the candidates'
///    likelihoods or the most likely (config `association`), and, when used, the compass reading
///    as an observation of the heading (control/localization/observation_model.hpp); particles
///    beyond the field's margin lose weight;
/// 3. recovery: the mean per-observation likelihood l feeds a slow and a fast average
///    (w_s += a_s (l - w_s), w_f likewise); when 1 - w_f / w_s exceeds min_injection, that
///    fraction (at most max_injection) of particles is replaced by poses from which one of the
///    frame's detections would be seen (sensor resetting; heading from the compass when it is
///    used), which brings a kidnapped robot's filter back; every resampling also injects
///    min_injection so new hypotheses keep arriving;
/// 4. resampling (low variance) when the effective sample size 1 / sum w^2 drops below
///    ess_fraction N, or when particles are injected;
/// 5. modes and the estimate (control/localization/pose_modes.hpp).
/// Knows nothing of the robot's loop: it is fed through its inputs only. All sizes are fixed by
/// the constructor; update_localization never allocates (tested with rt/allocation_counter).
#include <cstdint>
#include <span>
#include <vector>

#include "control/localization/filter_rng.hpp"
#include "control/localization/localization_config.hpp"
#include "control/localization/observation_model.hpp"
#include "control/localization/pose_modes.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::control {

/// What the localization publishes to the behaviours (trivially copyable, for rt::Mailbox).
struct LocalizationEstimate {
  static constexpr std::size_t kModes = 4;
  double t_s = 0.0;
  FieldPose pose;                      ///< the heaviest mode's mean
  std::array<double, 9> covariance{};  ///< of that mode, row-major over (x, y, theta)
  double confidence = 0.0;             ///< that mode's share of the weight
  std::uint32_t modes = 0;             ///< modes holding at least modes.min_weight
  std::array<FieldPose, kModes> mode_poses{};
  std::array<double, kModes> mode_weights{};
  double injected_fraction = 0.0;  ///< of the last update
  std::uint64_t updates = 0;
};

/// The immutable part: the field and the parameters (the field must outlive the model).
struct LocalizationModel {
  const FieldModel& field;
  LocalizationConfig config;
};

/// The mutable part, sized once from the model.
struct LocalizationData {
  /// Allocates everything the updates use; throws std::invalid_argument on a particle count the
  /// filter cannot run with.
  LocalizationData(const LocalizationModel& model, std::uint64_t seed);

  std::vector<Particle> particles;
  std::vector<Particle> resampled;          ///< scratch of the resampling step
  std::vector<PreparedLandmark> landmarks;  ///< by type, as FieldModel::landmarks()
  std::array<std::size_t, kLandmarkTypes + 1> type_begin{};
  std::vector<PreparedLine> lines;
  ModeScratch mode_scratch;
  std::array<PoseMode, kMaxModes> modes{};
  FilterRng rng;
  double w_slow = 0.0;
  double w_fast = 0.0;
  LocalizationEstimate estimate;
  std::uint64_t resamples = 0;
};

/// Spreads the particles uniformly over the field inside its lines, headings uniform (global
/// localization: nothing known).
void init_uniform(const LocalizationModel& model, LocalizationData& data) noexcept;

/// Spreads the particles around `pose` with the given standard deviations.
void init_around(const LocalizationModel& model, LocalizationData& data, const FieldPose& pose,
                 double sigma_xy_m, double sigma_theta_rad) noexcept;

/// One full update (see top); the estimate is in data.estimate. Loop-safe.
void update_localization(const LocalizationModel& model, LocalizationData& data,
                         const LocalizationInput& input) noexcept;

/// Step 1 alone.
void predict_particles(const LocalizationModel& model, LocalizationData& data,
                       const OdometryIncrement& u) noexcept;
/// Steps 2-4 alone.
void correct_particles(const LocalizationModel& model, LocalizationData& data,
                       const DetectionFrame& detections, const CompassReading& compass) noexcept;
/// Step 5 alone: recomputes the modes and data.estimate.
void estimate_pose(const LocalizationModel& model, LocalizationData& data, double t_s) noexcept;

}  // namespace capstep::control
