#include "sim/experiment/push_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace capstep::sim {
namespace {

PushRecord make(const std::string& controller, int push, double j, bool fell,
                std::vector<double> steps = {}) {
  PushRecord r;
  r.controller = controller;
  r.push = push;
  r.impulse_n_s = j;
  r.fell = fell;
  r.step_excess_energy = std::move(steps);
  return r;
}

TEST(PushAnalysis, WilsonIntervalMatchesPublishedValues) {
  // Wilson (1927) / Newcombe (1998), table I: 0/10 -> [0, 0.2775]; 1/29 -> [0.0061, 0.1718].
  auto a = wilson_interval(0, 10);
  EXPECT_NEAR(a[0], 0.0, 1e-4);
  EXPECT_NEAR(a[1], 0.2775, 1e-4);
  auto b = wilson_interval(1, 29);
  EXPECT_NEAR(b[0], 0.0061, 1e-4);
  EXPECT_NEAR(b[1], 0.1718, 1e-4);
}

TEST(PushAnalysis, FallProbabilityBinsByMagnitudeOnBothSides) {
  std::vector<PushRecord> rs{make("a", 0, 0.2, false), make("a", 1, -0.4, true),
                             make("a", 2, 8.9, true), make("a", 3, -9.0, false)};
  const auto bins = fall_probability(rs, 0.5, 9.0);
  ASSERT_EQ(bins.size(), 18u);
  EXPECT_EQ(bins[0].pushes, 2);
  EXPECT_EQ(bins[0].falls, 1);
  EXPECT_DOUBLE_EQ(bins[0].probability, 0.5);
  EXPECT_EQ(bins[17].pushes, 2);  // 8.9 and the edge value 9.0 land in the last bin
  EXPECT_EQ(bins[17].falls, 1);
  EXPECT_DOUBLE_EQ(minimal_fall_impulse(rs), 0.4);
  EXPECT_TRUE(std::isnan(minimal_fall_impulse({make("a", 0, 3, false)})));
}

TEST(PushAnalysis, HeatMapCountsEachCellOncePerFallingTrajectory) {
  PushRecord fall = make("a", 0, 5, true);
  fall.trajectory = {{0.0, 0.01, 0.01}, {0.01, 0.011, 0.012}, {0.02, 0.25, 1.0}};
  PushRecord stand = make("a", 1, 5, false);
  stand.trajectory = fall.trajectory;
  PhaseGrid grid;
  accumulate_fall_heat_map({fall, fall, stand}, grid);
  int total = 0;
  for (int c : grid.counts) total += c;
  EXPECT_EQ(total, 4);  // two falling trajectories x two distinct cells; the survivor adds none
  const double dy = (grid.y_max_m - grid.y_min_m) / grid.ny;
  const double dv = (grid.ydot_max_m_s - grid.ydot_min_m_s) / grid.nydot;
  const int iy = static_cast<int>(std::floor((0.01 - grid.y_min_m) / dy));
  const int iv = static_cast<int>(std::floor((0.01 - grid.ydot_min_m_s) / dv));
  EXPECT_EQ(grid.counts[iv * grid.ny + iy], 2);
}

TEST(PushAnalysis, StepEfficiencyIsOneMinusRatioOfMeans) {
  std::vector<PushRecord> rs;
  for (int i = 0; i < 50; ++i) rs.push_back(make("a", i, 4, false, {0.0, 2.0, 1.0, 0.5}));
  rs.push_back(make("a", 50, 9, true, {0.0, 100.0, 100.0}));  // falls are excluded
  const auto e = step_efficiency(rs, kCaptureStep);
  EXPECT_EQ(e.pushes, 50);
  EXPECT_NEAR(e.mean, 0.5, 1e-12);
  EXPECT_NEAR(e.ci_lo, 0.5, 1e-12);
  EXPECT_NEAR(e.ci_hi, 0.5, 1e-12);
  EXPECT_NEAR(step_efficiency(rs, kCaptureStep + 1).mean, 0.5, 1e-12);
  // Over the capture step and the next one together: 1 - 0.5 / 2.
  EXPECT_NEAR(energy_reduction(rs, kPushedStep, kCaptureStep + 1).mean, 0.75, 1e-12);
  EXPECT_EQ(energy_reduction(rs, kPushedStep, kCaptureStep + 1).pushes, 50);
  EXPECT_EQ(energy_reduction(rs, kCaptureStep, kCaptureStep).pushes, 0);
  // Pushes that did not record the later step do not count: a record ending at the capture step.
  rs.push_back(make("a", 51, 4, false, {0.0, 2.0, 0.1}));
  EXPECT_EQ(energy_reduction(rs, kPushedStep, kCaptureStep + 1).pushes, 50);
  EXPECT_EQ(step_efficiency(rs, kCaptureStep).pushes, 51);
}

TEST(PushAnalysis, BootstrapIntervalBracketsTheEstimateAndShrinksWithData) {
  std::vector<PushRecord> small, large;
  for (int i = 0; i < 400; ++i) {
    const double e0 = 1.0 + (i % 7), e1 = 0.3 * e0 + 0.2 * (i % 3);
    (i < 40 ? small : large).push_back(make("a", i, 4, false, {0, e0, e1}));
    if (i < 40) large.push_back(make("a", i, 4, false, {0, e0, e1}));
  }
  const auto s = step_efficiency(small, kCaptureStep), l = step_efficiency(large, kCaptureStep);
  EXPECT_LE(s.ci_lo, s.mean);
  EXPECT_GE(s.ci_hi, s.mean);
  EXPECT_LT(l.ci_hi - l.ci_lo, s.ci_hi - s.ci_lo);
}

// Five pushes whose means, medians and per-push ratios disagree (e_0 ; e_1 ; e_2 = e_1 / 2):
//   e_0 = 1, 2, 3, 4, 10   mean 4,   median 3
//   e_1 = 0.5, 0.5, 3, 1, 1   mean 1.2, median 1
//   1 - e_1 / e_0 = 0.5, 0.75, 0, 0.75, 0.9   median 0.75
// ratio of means 1 - 1.2 / 4 = 0.7, ratio of medians 1 - 1 / 3, median of ratios 0.75.
std::vector<PushRecord> disagreeing_pushes() {
  const double e0[] = {1, 2, 3, 4, 10}, e1[] = {0.5, 0.5, 3, 1, 1};
  std::vector<PushRecord> rs;
  for (int i = 0; i < 5; ++i) rs.push_back(make("a", i, 4, false, {0.0, e0[i], e1[i], e1[i] / 2}));
  rs.push_back(make("a", 5, 9, true, {0.0, 0.1, 100.0, 100.0}));  // falls are excluded
  return rs;
}

TEST(PushAnalysis, StepEfficiencyHasThreeReadingsWithKnownValues) {
  const auto rs = disagreeing_pushes();
  const StepEfficiency e = step_efficiency(rs, kCaptureStep);
  EXPECT_EQ(e.pushes, 5);
  EXPECT_EQ(e.ratio_pushes, 5);
  EXPECT_NEAR(e.ratio_of_means.value, 0.7, 1e-12);
  EXPECT_NEAR(e.ratio_of_medians.value, 1.0 - 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.median_of_ratios.value, 0.75, 1e-12);
  // The headline under its earlier names is the ratio of means.
  EXPECT_STREQ(kHeadlineEfficiencyReading, "ratio_of_means");
  EXPECT_EQ(e.mean, e.ratio_of_means.value);
  EXPECT_EQ(e.ci_lo, e.ratio_of_means.ci_lo);
  EXPECT_EQ(e.ci_hi, e.ratio_of_means.ci_hi);
  EXPECT_EQ(e.median_per_push, e.median_of_ratios.value);

  // The step after the capture step halves every push's energy: all three readings give 0.5.
  const StepEfficiency next = step_efficiency(rs, kCaptureStep + 1);
  for (const EfficiencyReading* r :
       {&next.ratio_of_means, &next.ratio_of_medians, &next.median_of_ratios})
    EXPECT_NEAR(r->value, 0.5, 1e-12);
  // Both steps, 1 - e_2 / e_0: 1 - 0.6 / 4; 1 - 0.5 / 3; ratios 0.75, 0.875, 0.5, 0.875, 0.95.
  const StepEfficiency two = energy_reduction(rs, kPushedStep, kCaptureStep + 1);
  EXPECT_NEAR(two.ratio_of_means.value, 0.85, 1e-12);
  EXPECT_NEAR(two.ratio_of_medians.value, 1.0 - 0.5 / 3.0, 1e-12);
  EXPECT_NEAR(two.median_of_ratios.value, 0.875, 1e-12);
}

TEST(PushAnalysis, StepEfficiencyMediansInterpolateAndSkipUndefinedRatios) {
  // Four pushes: e_0 = 1, 2, 3, 4 (median 2.5), e_1 = 1, 1, 1, 3 (median 1); ratios 0, 0.5, 2/3,
  // 0.25 (median (0.25 + 0.5) / 2). A fifth push without excess energy in the pushed step counts
  // in the means and medians but has no ratio.
  const double e0[] = {1, 2, 3, 4}, e1[] = {1, 1, 1, 3};
  std::vector<PushRecord> rs;
  for (int i = 0; i < 4; ++i) rs.push_back(make("a", i, 4, false, {0.0, e0[i], e1[i]}));
  StepEfficiency e = step_efficiency(rs, kCaptureStep);
  EXPECT_NEAR(e.ratio_of_means.value, 1.0 - 1.5 / 2.5, 1e-12);
  EXPECT_NEAR(e.ratio_of_medians.value, 1.0 - 1.0 / 2.5, 1e-12);
  EXPECT_NEAR(e.median_of_ratios.value, 0.375, 1e-12);
  rs.push_back(make("a", 4, 4, false, {0.0, 0.0, 0.5}));
  e = step_efficiency(rs, kCaptureStep);
  EXPECT_EQ(e.pushes, 5);
  EXPECT_EQ(e.ratio_pushes, 4);
  EXPECT_NEAR(e.ratio_of_means.value, 1.0 - 6.5 / 10.0, 1e-12);
  EXPECT_NEAR(e.ratio_of_medians.value, 1.0 - 1.0 / 2.0, 1e-12);
  EXPECT_NEAR(e.median_of_ratios.value, 0.375, 1e-12);
  // No pushes: every reading and interval is NaN.
  const StepEfficiency none = step_efficiency({make("a", 0, 9, true, {0, 1, 1})}, kCaptureStep);
  EXPECT_EQ(none.pushes, 0);
  EXPECT_TRUE(std::isnan(none.ratio_of_medians.value));
  EXPECT_TRUE(std::isnan(none.median_of_ratios.ci_hi));
}

// Every reading's bootstrap interval contains its value, is a real interval on scattered data,
// collapses on identical pushes, and is reproducible from the seed.
TEST(PushAnalysis, BootstrapIntervalsOfAllThreeReadingsContainTheirValues) {
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> energy(-3.0, 1.0);
  std::uniform_real_distribution<double> kept(0.2, 1.1);
  std::vector<PushRecord> rs, same;
  for (int i = 0; i < 300; ++i) {
    const double e0 = energy(rng);
    rs.push_back(make("a", i, 4, false, {0.0, e0, e0 * kept(rng)}));
    same.push_back(make("a", i, 4, false, {0.0, 2.0, 0.5}));
  }
  const StepEfficiency e = step_efficiency(rs, kCaptureStep);
  for (const EfficiencyReading* r : {&e.ratio_of_means, &e.ratio_of_medians, &e.median_of_ratios}) {
    EXPECT_LT(r->ci_lo, r->value);
    EXPECT_GT(r->ci_hi, r->value);
    EXPECT_GT(r->ci_hi - r->ci_lo, 0.01);
    EXPECT_LT(r->ci_hi - r->ci_lo, 0.5);
  }
  // Per push 1 - kept, kept ~ U(0.2, 1.1): the median of the ratios is near 1 - 0.65.
  EXPECT_NEAR(e.median_of_ratios.value, 0.35, 0.06);
  const StepEfficiency again = step_efficiency(rs, kCaptureStep);
  EXPECT_EQ(again.ratio_of_medians.ci_lo, e.ratio_of_medians.ci_lo);
  EXPECT_EQ(again.median_of_ratios.ci_hi, e.median_of_ratios.ci_hi);
  const StepEfficiency other = step_efficiency(rs, kCaptureStep, 2);
  EXPECT_NE(other.ratio_of_means.ci_lo, e.ratio_of_means.ci_lo) << "the seed is not used";
  const StepEfficiency flat = step_efficiency(same, kCaptureStep);
  for (const EfficiencyReading* r :
       {&flat.ratio_of_means, &flat.ratio_of_medians, &flat.median_of_ratios}) {
    EXPECT_NEAR(r->value, 0.75, 1e-12);
    EXPECT_NEAR(r->ci_lo, 0.75, 1e-12);
    EXPECT_NEAR(r->ci_hi, 0.75, 1e-12);
  }
  const StepEfficiency no_resamples = step_efficiency(rs, kCaptureStep, 1, 0);
  EXPECT_EQ(no_resamples.ratio_of_medians.value, e.ratio_of_medians.value);
  EXPECT_TRUE(std::isnan(no_resamples.ratio_of_medians.ci_lo)) << "no resamples, no interval";
}

// The energy figure draws a time sample only where at least max(20, 25 % of the controller's
// non-falling pushes) contribute; the count stays with the cut samples.
TEST(PushAnalysis, EnergyAfterImpactCutsSamplesWithTooFewPushes) {
  std::vector<PushRecord> rs;
  for (int i = 0; i < 30; ++i) {
    PushRecord r = make("a", i, 2, false);
    r.excess_energy_series.assign(i < 10 ? 200 : 100, 0.01 * (i + 1));
    rs.push_back(r);
  }
  for (int i = 30; i < 35; ++i) {  // falls contribute nothing, however long their series
    PushRecord r = make("a", i, 8, true);
    r.excess_energy_series.assign(300, 5.0);
    rs.push_back(r);
  }
  EXPECT_EQ(energy_after_impact_min_pushes(rs), 20);  // 25 % of 30 is 7.5: the floor of 20
  const auto d = energy_after_impact(rs, 300, energy_after_impact_min_pushes(rs));
  ASSERT_EQ(d.size(), 300u);
  EXPECT_EQ(d[0].n, 30);
  EXPECT_EQ(d[99].n, 30);
  EXPECT_NEAR(d[99].median, 0.155, 1e-12);  // the median of 0.01 .. 0.30
  EXPECT_EQ(d[100].n, 10);
  EXPECT_TRUE(std::isnan(d[100].median));
  EXPECT_TRUE(std::isnan(d[100].mean));
  EXPECT_TRUE(std::isnan(d[100].q3));
  EXPECT_EQ(d[250].n, 0);
  EXPECT_TRUE(std::isnan(d[250].median));
  // Uncut, the ten long windows alone would make the tail.
  const auto raw = energy_after_impact(rs, 300);
  EXPECT_EQ(raw[150].n, 10);
  EXPECT_NEAR(raw[150].median, 0.055, 1e-12);

  // 25 % of 200 non-falling pushes is 50: 49 contributing is too few.
  std::vector<PushRecord> many;
  for (int i = 0; i < 200; ++i) {
    PushRecord r = make("a", i, 2, false);
    r.excess_energy_series.assign(i < 49 ? 80 : (i < 50 ? 60 : 40), 1.0);
    many.push_back(r);
  }
  EXPECT_EQ(energy_after_impact_min_pushes(many), 50);
  const auto m = energy_after_impact(many, 80, energy_after_impact_min_pushes(many));
  EXPECT_EQ(m[59].n, 50);
  EXPECT_NEAR(m[59].median, 1.0, 1e-12);
  EXPECT_EQ(m[60].n, 49);
  EXPECT_TRUE(std::isnan(m[60].median));
}

TEST(PushAnalysis, LearningCurveWindowsByPushIndex) {
  std::vector<PushRecord> rs;
  for (int i = 0; i < 100; ++i)
    rs.push_back(make("a", i, 4, i % 10 == 0, {0, 1.0, i < 50 ? 0.8 : 0.2}));
  const auto curve = learning_curve(rs, 50);
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_NEAR(curve[0].efficiency.mean, 0.2, 1e-12);
  EXPECT_NEAR(curve[1].efficiency.mean, 0.8, 1e-12);
  EXPECT_NEAR(curve[0].fall_rate, 0.1, 1e-12);
}

// Pushes drawn from a known logistic law: the fit finds its 10 % and 50 % impulses, inside its
// bootstrap intervals; fits without a finite maximum are refused, not extrapolated.
TEST(PushAnalysis, LogisticFitRecoversTheFallThresholdOfAKnownLaw) {
  const double a = -6.0, b = 1.5;  // J50 = 4 N s, J10 = (6 - ln 9) / 1.5 = 2.535 N s
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> impulse(-9.0, 9.0), u(0.0, 1.0);
  std::vector<PushRecord> rs;
  for (int i = 0; i < 4000; ++i) {
    const double j = impulse(rng);
    const double p = 1.0 / (1.0 + std::exp(-(a + b * std::abs(j))));
    rs.push_back(make("a", i, j, u(rng) < p));
  }
  const FallFit f = fit_fall_probability(rs, 1, 200);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.impulse_50_n_s, 4.0, 0.15);
  EXPECT_NEAR(f.impulse_10_n_s, (6.0 - std::log(9.0)) / 1.5, 0.2);
  EXPECT_LT(f.impulse_50_ci_lo, 4.0);
  EXPECT_GT(f.impulse_50_ci_hi, 4.0);
  EXPECT_LT(f.impulse_10_ci_lo, f.impulse_10_n_s);
  EXPECT_GT(f.impulse_10_ci_hi, f.impulse_10_n_s);
  EXPECT_NEAR(f.impulse_at(0.5), f.impulse_50_n_s, 1e-12);

  std::vector<PushRecord> none, all, separated, backwards;
  for (int i = 0; i < 100; ++i) {
    const double j = 9.0 * i / 100.0;
    none.push_back(make("a", i, j, false));
    all.push_back(make("a", i, j, true));
    separated.push_back(make("a", i, j, j > 4.0));
    backwards.push_back(make("a", i, j, j < 4.5 ? i % 3 != 0 : i % 3 == 0));
  }
  EXPECT_FALSE(fit_fall_probability(none).ok);
  EXPECT_FALSE(fit_fall_probability(all).ok);
  EXPECT_FALSE(fit_fall_probability(separated).ok);
  EXPECT_FALSE(fit_fall_probability(backwards).ok) << "falls that get rarer with the impulse";
  EXPECT_TRUE(std::isnan(fit_fall_probability(separated).impulse_50_n_s));

  // A law whose 10 % impulse lies below 0 and whose 50 % lies beyond the pushes: not extrapolated.
  std::vector<PushRecord> shallow;
  for (int i = 0; i < 2000; ++i) {
    const double j = impulse(rng);
    shallow.push_back(
        make("a", i, j, u(rng) < 1.0 / (1.0 + std::exp(-(-1.5 + 0.05 * std::abs(j))))));
  }
  const FallFit s = fit_fall_probability(shallow, 1, 0);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(s.impulse_at(0.1), 0.0);
  EXPECT_GT(s.impulse_at(0.5), 9.0);
  EXPECT_TRUE(std::isnan(s.impulse_10_n_s));
  EXPECT_TRUE(std::isnan(s.impulse_50_n_s));
  EXPECT_TRUE(std::isnan(s.impulse_50_ci_lo)) << "no resamples, no interval";
}

TEST(PushRecords, RoundTripThroughCsv) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_push_records_test";
  std::filesystem::remove_all(dir);
  PushRecord r = make("timing", 3, -4.25, true, {0.1, 0.2, 0.3});
  r.run = 2;
  r.gait_phase = 0.375;
  r.time_to_fall_s = 1.5;
  r.window_s = 1.5;
  r.excess_energy_series = {1, 2, 3};
  r.trajectory = {{0, 0.1, -0.2}, {0.01, 0.11, -0.19}};
  PushRecord calm = make("open_loop", 0, 1.0, false);
  calm.window_s = 4.75;
  calm.recovered = true;
  write_push_records(dir, {r, calm});
  const auto back = read_push_records(dir);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].controller, "timing");
  EXPECT_EQ(back[0].run, 2);
  EXPECT_DOUBLE_EQ(back[0].impulse_n_s, -4.25);
  EXPECT_TRUE(back[0].fell);
  EXPECT_DOUBLE_EQ(back[0].window_s, 1.5);
  EXPECT_FALSE(back[0].recovered);
  EXPECT_EQ(back[0].step_excess_energy, r.step_excess_energy);
  EXPECT_EQ(back[0].excess_energy_series, r.excess_energy_series);
  ASSERT_EQ(back[0].trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].trajectory[1].ydot_m_s, -0.19);
  EXPECT_FALSE(back[1].fell);
  EXPECT_TRUE(back[1].recovered);
  EXPECT_DOUBLE_EQ(back[1].window_s, 4.75);
  std::filesystem::remove_all(dir);
}

TEST(PushRecords, MalformedShardNamesFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_push_records_bad";
  std::filesystem::remove_all(dir);
  write_push_records(dir, {make("timing", 0, 1.0, false)});
  {
    std::ofstream out(dir / "pushes.csv", std::ios::app);
    out << "timing,0,1,abc,0,0,0,0.01,3.2,1\n";
  }
  try {
    read_push_records(dir);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pushes.csv:3: 'abc' is not a number"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(dir / "steps.csv");
  std::ofstream(dir / "pushes.csv") << "controller,run,push,impulse_n_s,gait_phase,fell,"
                                       "time_to_fall_s,energy_dt_s,window_s,recovered\n";
  EXPECT_THROW(read_push_records(dir), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace capstep::sim
