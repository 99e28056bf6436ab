#include "sim/field/localization_campaign.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace capstep::sim {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

std::string LocalizationVariant::name() const {
  return std::string(control::association_name(association)) +
         (compass ? "_with_compass" : "_without_compass");
}

std::vector<LocalizationVariant> all_localization_variants() {
  return {{control::Association::sampled, true},
          {control::Association::max_likelihood, true},
          {control::Association::sampled, false},
          {control::Association::max_likelihood, false}};
}

TrialSetSummary summarise_trials(const std::vector<TrialResult>& results) {
  TrialSetSummary s;
  s.trials = static_cast<int>(results.size());
  std::vector<double> convergence, final_error;
  std::size_t frames = results.empty() ? 0 : results.front().samples.size();
  for (const TrialResult& r : results) {
    s.correct += r.correct_at_end ? 1 : 0;
    s.mirrored += r.mirrored_at_end ? 1 : 0;
    if (r.convergence_s >= 0.0) convergence.push_back(r.convergence_s);
    final_error.push_back(r.final_position_error_m);
    frames = std::min(frames, r.samples.size());
  }
  if (s.trials > 0) {
    s.correct_fraction = static_cast<double>(s.correct) / s.trials;
    s.mirrored_fraction = static_cast<double>(s.mirrored) / s.trials;
  }
  s.median_convergence_s = median(convergence);
  s.p90_convergence_s = quantile(convergence, 0.9);
  if (!convergence.empty()) {
    double sum = 0.0;
    for (double c : convergence) sum += c;
    s.mean_convergence_s = sum / static_cast<double>(convergence.size());
  }
  s.median_final_error_m = median(final_error);
  std::vector<double> errors(results.size());
  for (std::size_t f = 0; f < frames; ++f) {
    int correct = 0, mirrored = 0;
    for (std::size_t i = 0; i < results.size(); ++i) {
      const TrialSample& x = results[i].samples[f];
      correct += x.correct ? 1 : 0;
      mirrored += x.mirrored ? 1 : 0;
      errors[i] = x.position_error_m;
    }
    s.t_s.push_back(results.front().samples[f].t_s);
    s.correct_over_time.push_back(static_cast<double>(correct) / s.trials);
    s.mirrored_over_time.push_back(static_cast<double>(mirrored) / s.trials);
    s.median_error_over_time_m.push_back(median(errors));
  }
  return s;
}

std::vector<VariantResults> run_localization_campaign(
    const control::FieldModel& field, const control::LocalizationConfig& localization,
    const PerceptionConfig& perception, const std::vector<LocalizationVariant>& variants,
    const CampaignSpec& spec, const std::function<void(std::size_t, std::size_t)>& progress) {
  // Jobs: variant-major, then the random starts, then the kidnapped trials. Trial k of a kind has
  // the same seed in every variant.
  const std::size_t per_variant = static_cast<std::size_t>(spec.trials + spec.kidnapped_trials);
  const std::size_t total = per_variant * variants.size();
  std::vector<TrialResult> results(total);
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < total;) {
      const std::size_t v = j / per_variant, k = j % per_variant;
      TrialSpec t = spec.base;
      t.kidnap = k >= static_cast<std::size_t>(spec.trials);
      t.seed = spec.seed * 1000003ULL + k * 7919ULL + (t.kidnap ? 500009ULL : 0ULL);
      control::LocalizationConfig cfg = localization;
      cfg.association = variants[v].association;
      cfg.compass.use = variants[v].compass;
      try {
        results[j] = run_localization_trial(field, cfg, perception, t);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      done.fetch_add(1);
    }
  };
  int jobs = spec.jobs > 0 ? spec.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(total)));
  std::vector<std::thread> threads;
  for (int i = 0; i < jobs; ++i) threads.emplace_back(worker);
  while (done.load() < total) {
    if (progress) progress(done.load(), total);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (auto& th : threads) th.join();
  if (progress) progress(total, total);
  if (failure) std::rethrow_exception(failure);

  std::vector<VariantResults> out;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const auto begin = results.begin() + static_cast<std::ptrdiff_t>(v * per_variant);
    const auto mid = begin + spec.trials;
    const auto end = begin + static_cast<std::ptrdiff_t>(per_variant);
    out.push_back({variants[v], summarise_trials(std::vector<TrialResult>(begin, mid)),
                   summarise_trials(std::vector<TrialResult>(mid, end))});
  }
  return out;
}

}  // namespace capstep::sim
