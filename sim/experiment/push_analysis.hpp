#pragma once
/// The push experiment's figures, computed from push records (paper, "Experimental Results"):
/// 1. probability to fall against impulse magnitude, with Wilson 95 % intervals;
/// 2. the phase-space fall heat map: each falling trajectory, backtracked from the fall to the
///    first frame of its push, adds one to every (y, ydot) cell it touched;
/// 3. lateral excess orbital energy after the push, synchronised at the impact and per step;
/// 4. the step efficiency of the capture step, 1 - e_capture / e_pushed, in three readings (the
///    ratio of the means, the headline; the ratio of the medians; the median of the per-push
///    ratios), each with a bootstrap 95 % interval, and its learning curve over the push index.
/// Offline code: allocates freely, never runs in the loop.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/experiment/push_record.hpp"

namespace capstep::sim {

/// Fall counts in one |J| bin.
struct FallBin {
  double impulse_lo_n_s = 0.0, impulse_hi_n_s = 0.0;
  int pushes = 0, falls = 0;
  double probability = 0.0, ci_lo = 0.0, ci_hi = 0.0;  ///< Wilson score interval, 95 %
};

/// Wilson score interval for k successes in n trials at z (1.96 for 95 %).
std::array<double, 2> wilson_interval(int k, int n, double z = 1.96);

/// Fall probability in bins of |J| of width `bin_n_s` from 0 to `max_n_s`.
std::vector<FallBin> fall_probability(const std::vector<PushRecord>& records, double bin_n_s,
                                      double max_n_s);

/// Smallest |J| that made the robot fall; NaN when nothing fell.
double minimal_fall_impulse(const std::vector<PushRecord>& records);

/// Logistic fit of the fall probability against the impulse magnitude,
/// P(fall | |J|) = 1 / (1 + exp(-(a + b |J|))), by maximum likelihood (Newton's method). The
/// impulse at which a controller falls with probability p is a steadier measure of its tip-over
/// threshold than the smallest impulse that ever made it fall, which one unlucky push sets.
struct FallFit {
  /// false: no falls, no survivals, perfectly separated (no finite fit), or falls that get rarer
  /// with |J| (b <= 0).
  bool ok = false;
  double a = 0.0, b = 0.0;
  /// |J| at 10 % and 50 % fall probability; NaN outside [0, the largest |J| pushed].
  double impulse_10_n_s = 0.0, impulse_50_n_s = 0.0;
  /// Bootstrap percentile, 95 %; NaN unless at least 99 % of the resamples have a finite fit.
  double impulse_50_ci_lo = 0.0, impulse_50_ci_hi = 0.0;
  double impulse_10_ci_lo = 0.0, impulse_10_ci_hi = 0.0;
  /// |J| at fall probability p (0 < p < 1) from the fit.
  double impulse_at(double p) const noexcept;
};
FallFit fit_fall_probability(const std::vector<PushRecord>& records, std::uint64_t seed = 1,
                             int resamples = 1000);

/// A regular grid over the mirrored lateral phase plane.
struct PhaseGrid {
  double y_min_m = -0.3, y_max_m = 0.3;
  double ydot_min_m_s = -1.2, ydot_max_m_s = 1.2;
  int ny = 60, nydot = 60;
  std::vector<int> counts;  ///< ny * nydot, row-major in ydot (counts[iydot * ny + iy])
};

/// Adds every falling trajectory to `grid` (each cell at most once per trajectory).
void accumulate_fall_heat_map(const std::vector<PushRecord>& records, PhaseGrid& grid);

/// Mean and quartiles of a quantity across pushes.
struct Distribution {
  int n = 0;
  double mean = 0.0, min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0;
};
Distribution describe(std::vector<double> values);

/// Excess energy after the impact, per time sample, over the pushes that did not fall. `n` is the
/// number of pushes contributing to the sample (their series reach it). Samples with fewer than
/// `min_pushes` contributing keep `n` but have NaN statistics: the tail of the figure, where only
/// the longest windows remain, is cut rather than drawn from a handful of pushes.
std::vector<Distribution> energy_after_impact(const std::vector<PushRecord>& records,
                                              std::size_t samples, int min_pushes = 0);

/// The figure's rule for `min_pushes`: a time sample is drawn where at least
/// max(20, ceil(25 % of the non-falling pushes)) contribute (docs/push_experiment.md).
inline constexpr int kEnergyMinPushes = 20;
inline constexpr double kEnergyMinFraction = 0.25;
int energy_after_impact_min_pushes(const std::vector<PushRecord>& records);

/// Excess energy per step index (kPrePushStep...), over the pushes that did not fall.
std::vector<Distribution> energy_per_step(const std::vector<PushRecord>& records,
                                          std::size_t steps);

/// One reading of a step efficiency with its bootstrap percentile interval (95 %, over pushes
/// resampled with replacement); NaN where undefined (no pushes, a zero denominator).
struct EfficiencyReading {
  double value = 0.0, ci_lo = 0.0, ci_hi = 0.0;
};

/// Step efficiency 1 - e_s / e_{s-1} of step `step` (kCaptureStep for the paper's figure), over
/// the N non-falling pushes with both energies recorded, read three ways:
///   ratio_of_means   1 - mean(e_s) / mean(e_{s-1})        the headline (every push weighs by its
///                                                         energy; small pushes at noise level
///                                                         cannot blow it up);
///   ratio_of_medians 1 - median(e_s) / median(e_{s-1})    what the paper's box plots show;
///   median_of_ratios median_i (1 - e_{s,i} / e_{s-1,i})   over the pushes with e_{s-1,i} > 0.
/// Medians are quantile_sorted(., 0.5) (linear interpolation); the three intervals come from the
/// same resamples.
struct StepEfficiency {
  int pushes = 0;        ///< N, non-falling pushes with both energies recorded
  int ratio_pushes = 0;  ///< of them, those with e_{s-1} > 0 (the median of ratios' sample)
  EfficiencyReading ratio_of_means, ratio_of_medians, median_of_ratios;
  /// The headline (ratio_of_means) under the names its earlier readers use.
  double mean = 0.0, ci_lo = 0.0, ci_hi = 0.0;
  double median_per_push = 0.0;  ///< median_of_ratios.value
};
/// Which reading the report leads with, as named in summary.json.
inline constexpr const char* kHeadlineEfficiencyReading = "ratio_of_means";
StepEfficiency step_efficiency(const std::vector<PushRecord>& records, std::size_t step,
                               std::uint64_t seed = 1, int resamples = 2000);
/// The same over several steps: 1 - e_to / e_from (three readings), from < to, over the
/// non-falling pushes with both recorded. step_efficiency(r, s) is energy_reduction(r, s - 1, s).
StepEfficiency energy_reduction(const std::vector<PushRecord>& records, std::size_t from,
                                std::size_t to, std::uint64_t seed = 1, int resamples = 2000);

/// Capture-step efficiency over consecutive windows of `window` pushes (by push index).
struct LearningPoint {
  int first_push = 0, last_push = 0;
  StepEfficiency efficiency;
  double fall_rate = 0.0;
};
std::vector<LearningPoint> learning_curve(const std::vector<PushRecord>& records, int window);

/// The records of one controller.
std::vector<PushRecord> select_controller(const std::vector<PushRecord>& records,
                                          const std::string& controller);

}  // namespace capstep::sim
