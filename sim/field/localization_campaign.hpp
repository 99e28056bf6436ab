#pragma once
/// The localization experiment: many trials (sim/field/localization_trial.hpp) per filter
/// variant (association sampled or maximum likelihood, compass on or off), from random poses and
/// kidnapped, run on worker threads (no ODE here, so threads reproduce serial runs exactly: each
/// trial owns its generators), summarised per variant: the fraction ending correct and mirrored,
/// convergence times, and the error over time.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "control/localization/localization_config.hpp"
#include "sim/field/localization_trial.hpp"

namespace capstep::sim {

struct LocalizationVariant {
  control::Association association = control::Association::sampled;
  bool compass = true;
  /// "sampled_with_compass", ...
  std::string name() const;
};

/// The four variants of the paper's comparison.
std::vector<LocalizationVariant> all_localization_variants();

struct TrialSetSummary {
  int trials = 0;
  int correct = 0;   ///< ending within the tolerances of the true pose
  int mirrored = 0;  ///< ending within the tolerances of the mirrored pose
  double correct_fraction = 0.0;
  double mirrored_fraction = 0.0;
  double median_convergence_s = -1.0;  ///< over the trials that converged; -1 when none did
  double mean_convergence_s = -1.0;
  double p90_convergence_s = -1.0;
  double median_final_error_m = 0.0;
  std::vector<double> t_s;                ///< frame times
  std::vector<double> correct_over_time;  ///< fraction of trials correct at each frame
  std::vector<double> mirrored_over_time;
  std::vector<double> median_error_over_time_m;
};

struct VariantResults {
  LocalizationVariant variant;
  TrialSetSummary random_start;
  TrialSetSummary kidnapped;
};

struct CampaignSpec {
  int trials = 200;            ///< from random poses
  int kidnapped_trials = 100;  ///< kidnapped at base.kidnap_at_s
  TrialSpec base;              ///< duration, tolerances, kidnap time (seed and kidnap ignored)
  std::uint64_t seed = 1;
  int jobs = 0;  ///< worker threads; 0: one per core
};

/// Runs every trial of every variant; `progress(done, total)` is called from the calling thread
/// about every 0.2 s and at the end.
std::vector<VariantResults> run_localization_campaign(
    const control::FieldModel& field, const control::LocalizationConfig& localization,
    const PerceptionConfig& perception, const std::vector<LocalizationVariant>& variants,
    const CampaignSpec& spec, const std::function<void(std::size_t, std::size_t)>& progress);

/// The summary of a set of trial results (exposed for tests).
TrialSetSummary summarise_trials(const std::vector<TrialResult>& results);

}  // namespace capstep::sim
