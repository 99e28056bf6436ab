#include "sim/experiment/push_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace capstep::sim {

std::array<double, 2> wilson_interval(int k, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double p = static_cast<double>(k) / n, z2 = z * z, nn = n;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<FallBin> fall_probability(const std::vector<PushRecord>& records, double bin_n_s,
                                      double max_n_s) {
  const int bins = static_cast<int>(std::ceil(max_n_s / bin_n_s - 1e-9));
  std::vector<FallBin> out(static_cast<std::size_t>(std::max(bins, 0)));
  for (int b = 0; b < bins; ++b) {
    out[b].impulse_lo_n_s = b * bin_n_s;
    out[b].impulse_hi_n_s = (b + 1) * bin_n_s;
  }
  for (const auto& r : records) {
    const int b = std::min(bins - 1, static_cast<int>(std::abs(r.impulse_n_s) / bin_n_s));
    if (b < 0) continue;
    ++out[b].pushes;
    if (r.fell) ++out[b].falls;
  }
  for (auto& bin : out) {
    bin.probability = bin.pushes ? static_cast<double>(bin.falls) / bin.pushes : 0.0;
    const auto ci = wilson_interval(bin.falls, bin.pushes);
    bin.ci_lo = ci[0];
    bin.ci_hi = ci[1];
  }
  return out;
}

double minimal_fall_impulse(const std::vector<PushRecord>& records) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const auto& r : records)
    if (r.fell && !(std::abs(r.impulse_n_s) >= best)) best = std::abs(r.impulse_n_s);
  return best;
}

namespace {

double quantile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

// Maximum-likelihood logistic regression of y on x (Newton's method on the 2x2 Hessian). False when
// the likelihood has no finite maximum (one class only, or the classes separated by x).
bool logistic_fit(const std::vector<double>& x, const std::vector<char>& y, double& a, double& b) {
  a = 0.0;
  b = 0.0;
  for (int it = 0; it < 100; ++it) {
    double g0 = 0.0, g1 = 0.0, h00 = 0.0, h01 = 0.0, h11 = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double p = 1.0 / (1.0 + std::exp(-(a + b * x[i])));
      const double w = p * (1.0 - p);
      g0 += y[i] - p;
      g1 += (y[i] - p) * x[i];
      h00 += w;
      h01 += w * x[i];
      h11 += w * x[i] * x[i];
    }
    const double det = h00 * h11 - h01 * h01;
    if (!(det > 1e-12 * (h00 * h11 + 1e-300))) return false;
    const double da = (h11 * g0 - h01 * g1) / det, db = (h00 * g1 - h01 * g0) / det;
    a += da;
    b += db;
    if (!std::isfinite(a) || !std::isfinite(b) || std::abs(b) > 1e3) return false;
    if (std::abs(da) < 1e-10 && std::abs(db) < 1e-10) return true;
  }
  return false;
}

double impulse_at(double a, double b, double p) { return (std::log(p / (1.0 - p)) - a) / b; }

}  // namespace

double FallFit::impulse_at(double p) const noexcept {
  return ok ? sim::impulse_at(a, b, p) : std::numeric_limits<double>::quiet_NaN();
}

FallFit fit_fall_probability(const std::vector<PushRecord>& records, std::uint64_t seed,
                             int resamples) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FallFit f;
  f.impulse_10_n_s = f.impulse_50_n_s = nan;
  f.impulse_10_ci_lo = f.impulse_10_ci_hi = f.impulse_50_ci_lo = f.impulse_50_ci_hi = nan;
  std::vector<double> x;
  std::vector<char> y;
  for (const auto& r : records) {
    x.push_back(std::abs(r.impulse_n_s));
    y.push_back(r.fell ? 1 : 0);
  }
  if (!logistic_fit(x, y, f.a, f.b) || !(f.b > 0.0)) return f;
  f.ok = true;
  // Only impulses inside the pushed range are measured, not extrapolated.
  const double j_max = *std::max_element(x.begin(), x.end());
  const auto inside = [&](double j) { return j >= 0.0 && j <= j_max ? j : nan; };
  f.impulse_10_n_s = inside(f.impulse_at(0.1));
  f.impulse_50_n_s = inside(f.impulse_at(0.5));
  if (resamples <= 0) return f;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> j10, j50, bx(x.size());
  std::vector<char> by(x.size());
  for (int k = 0; k < resamples; ++k) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::size_t j = pick(rng);
      bx[i] = x[j];
      by[i] = y[j];
    }
    double a = 0.0, b = 0.0;
    if (!logistic_fit(bx, by, a, b) || !(b > 0.0)) continue;
    j10.push_back(sim::impulse_at(a, b, 0.1));
    j50.push_back(sim::impulse_at(a, b, 0.5));
  }
  // Dropping the resamples without a finite fit (the steep ones) would bias the interval: give
  // none unless nearly all fit.
  if (static_cast<double>(j50.size()) < 0.99 * resamples) return f;
  std::sort(j10.begin(), j10.end());
  std::sort(j50.begin(), j50.end());
  if (std::isfinite(f.impulse_10_n_s)) {
    f.impulse_10_ci_lo = quantile_sorted(j10, 0.025);
    f.impulse_10_ci_hi = quantile_sorted(j10, 0.975);
  }
  if (std::isfinite(f.impulse_50_n_s)) {
    f.impulse_50_ci_lo = quantile_sorted(j50, 0.025);
    f.impulse_50_ci_hi = quantile_sorted(j50, 0.975);
  }
  return f;
}

void accumulate_fall_heat_map(const std::vector<PushRecord>& records, PhaseGrid& grid) {
  grid.counts.assign(static_cast<std::size_t>(grid.ny) * grid.nydot, 0);
  const double dy = (grid.y_max_m - grid.y_min_m) / grid.ny;
  const double dv = (grid.ydot_max_m_s - grid.ydot_min_m_s) / grid.nydot;
  std::vector<char> touched(grid.counts.size());
  for (const auto& r : records) {
    if (!r.fell) continue;
    std::fill(touched.begin(), touched.end(), 0);
    for (const auto& s : r.trajectory) {
      const int iy = static_cast<int>(std::floor((s.y_m - grid.y_min_m) / dy));
      const int iv = static_cast<int>(std::floor((s.ydot_m_s - grid.ydot_min_m_s) / dv));
      if (iy < 0 || iy >= grid.ny || iv < 0 || iv >= grid.nydot) continue;
      touched[static_cast<std::size_t>(iv) * grid.ny + iy] = 1;
    }
    for (std::size_t i = 0; i < touched.size(); ++i) grid.counts[i] += touched[i];
  }
}

Distribution describe(std::vector<double> values) {
  Distribution d;
  d.n = static_cast<int>(values.size());
  if (values.empty()) {
    d.mean = d.min = d.q1 = d.median = d.q3 = d.max = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  d.mean = sum / values.size();
  d.min = values.front();
  d.max = values.back();
  d.q1 = quantile_sorted(values, 0.25);
  d.median = quantile_sorted(values, 0.5);
  d.q3 = quantile_sorted(values, 0.75);
  return d;
}

std::vector<Distribution> energy_after_impact(const std::vector<PushRecord>& records,
                                              std::size_t samples, int min_pushes) {
  std::vector<Distribution> out(samples);
  std::vector<double> column;
  for (std::size_t i = 0; i < samples; ++i) {
    column.clear();
    for (const auto& r : records)
      if (!r.fell && i < r.excess_energy_series.size()) column.push_back(r.excess_energy_series[i]);
    if (static_cast<int>(column.size()) >= min_pushes) {
      out[i] = describe(column);
    } else {
      out[i] = describe({});
      out[i].n = static_cast<int>(column.size());
    }
  }
  return out;
}

int energy_after_impact_min_pushes(const std::vector<PushRecord>& records) {
  int stood = 0;
  for (const auto& r : records) stood += r.fell ? 0 : 1;
  return std::max(kEnergyMinPushes, static_cast<int>(std::ceil(kEnergyMinFraction * stood)));
}

std::vector<Distribution> energy_per_step(const std::vector<PushRecord>& records,
                                          std::size_t steps) {
  std::vector<Distribution> out(steps);
  std::vector<double> column;
  for (std::size_t s = 0; s < steps; ++s) {
    column.clear();
    for (const auto& r : records)
      if (!r.fell && s < r.step_excess_energy.size()) column.push_back(r.step_excess_energy[s]);
    out[s] = describe(column);
  }
  return out;
}

StepEfficiency step_efficiency(const std::vector<PushRecord>& records, std::size_t step,
                               std::uint64_t seed, int resamples) {
  if (step == 0) return StepEfficiency{};
  return energy_reduction(records, step - 1, step, seed, resamples);
}

namespace {

// The three readings of 1 - e_to / e_from on one sample of pushes (before[i], after[i]; ratio[i]
// is 1 - after[i] / before[i], NaN where before[i] is 0). Sorts its scratch copies.
struct Readings {
  double ratio_of_means, ratio_of_medians, median_of_ratios;
};
Readings read_efficiency(const std::vector<double>& before, const std::vector<double>& after,
                         const std::vector<double>& ratio, std::vector<double>& scratch) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double sb = 0.0, sa = 0.0;
  for (double v : before) sb += v;
  for (double v : after) sa += v;
  const auto median = [&](const std::vector<double>& v) {
    scratch.clear();
    for (double x : v)
      if (!std::isnan(x)) scratch.push_back(x);
    std::sort(scratch.begin(), scratch.end());
    return quantile_sorted(scratch, 0.5);
  };
  const double mb = median(before), ma = median(after);
  return {sb > 0.0 ? 1.0 - sa / sb : nan, mb > 0.0 ? 1.0 - ma / mb : nan, median(ratio)};
}

EfficiencyReading percentile_interval(double value, std::vector<double>& boot) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(value)) return {nan, nan, nan};
  std::sort(boot.begin(), boot.end());
  return {value, quantile_sorted(boot, 0.025), quantile_sorted(boot, 0.975)};
}

}  // namespace

StepEfficiency energy_reduction(const std::vector<PushRecord>& records, std::size_t from,
                                std::size_t to, std::uint64_t seed, int resamples) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StepEfficiency eff;
  eff.ratio_of_means = eff.ratio_of_medians = eff.median_of_ratios = {nan, nan, nan};
  eff.mean = eff.ci_lo = eff.ci_hi = eff.median_per_push = nan;
  if (from >= to) return eff;
  std::vector<double> before, after, ratio;
  for (const auto& r : records) {
    if (r.fell || r.step_excess_energy.size() <= to) continue;
    const double e0 = r.step_excess_energy[from], e1 = r.step_excess_energy[to];
    if (!std::isfinite(e0) || !std::isfinite(e1)) continue;
    before.push_back(e0);
    after.push_back(e1);
    // Per-push ratios are undefined for a push that left no excess energy in the earlier step.
    ratio.push_back(e0 > 0.0 ? 1.0 - e1 / e0 : nan);
    eff.ratio_pushes += e0 > 0.0 ? 1 : 0;
  }
  eff.pushes = static_cast<int>(before.size());
  if (before.empty()) return eff;
  std::vector<double> scratch;
  const Readings point = read_efficiency(before, after, ratio, scratch);
  // Resample pushes with replacement, all three readings from the same resamples (the draws
  // are those the ratio of means has always used, so its interval is unchanged).
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, before.size() - 1);
  std::vector<double> b(before.size()), a(before.size()), q(before.size());
  std::vector<double> boot_means, boot_medians, boot_ratios;
  for (auto* v : {&boot_means, &boot_medians, &boot_ratios})
    v->reserve(static_cast<std::size_t>(std::max(resamples, 0)));
  for (int k = 0; k < resamples; ++k) {
    for (std::size_t i = 0; i < before.size(); ++i) {
      const std::size_t j = pick(rng);
      b[i] = before[j];
      a[i] = after[j];
      q[i] = ratio[j];
    }
    const Readings r = read_efficiency(b, a, q, scratch);
    if (std::isfinite(r.ratio_of_means)) boot_means.push_back(r.ratio_of_means);
    if (std::isfinite(r.ratio_of_medians)) boot_medians.push_back(r.ratio_of_medians);
    if (std::isfinite(r.median_of_ratios)) boot_ratios.push_back(r.median_of_ratios);
  }
  eff.ratio_of_means = percentile_interval(point.ratio_of_means, boot_means);
  eff.ratio_of_medians = percentile_interval(point.ratio_of_medians, boot_medians);
  eff.median_of_ratios = percentile_interval(point.median_of_ratios, boot_ratios);
  eff.mean = eff.ratio_of_means.value;
  eff.ci_lo = eff.ratio_of_means.ci_lo;
  eff.ci_hi = eff.ratio_of_means.ci_hi;
  eff.median_per_push = eff.median_of_ratios.value;
  return eff;
}

std::vector<LearningPoint> learning_curve(const std::vector<PushRecord>& records, int window) {
  std::vector<LearningPoint> out;
  if (window <= 0 || records.empty()) return out;
  int last = 0;
  for (const auto& r : records) last = std::max(last, r.push);
  for (int first = 0; first <= last; first += window) {
    std::vector<PushRecord> slice;
    int falls = 0;
    for (const auto& r : records)
      if (r.push >= first && r.push < first + window) {
        slice.push_back(r);
        falls += r.fell ? 1 : 0;
      }
    if (slice.empty()) continue;
    LearningPoint p;
    p.first_push = first;
    p.last_push = first + window - 1;
    p.efficiency = step_efficiency(slice, kCaptureStep, 7, 500);
    p.fall_rate = static_cast<double>(falls) / slice.size();
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<PushRecord> select_controller(const std::vector<PushRecord>& records,
                                          const std::string& controller) {
  std::vector<PushRecord> out;
  for (const auto& r : records)
    if (r.controller == controller) out.push_back(r);
  return out;
}

}  // namespace capstep::sim
