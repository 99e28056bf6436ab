#include "sim/experiment/push_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

namespace capstep::sim {
namespace {

std::vector<PushRecord> synthetic_campaign() {
  std::vector<PushRecord> rs;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> j(-9, 9), u(0, 1);
  const double omega = 5.0;
  for (const auto& c : canonical_controllers()) {
    const double limit = c == "open_loop" ? 3.0 : 6.0;
    for (int i = 0; i < 120; ++i) {
      PushRecord r;
      r.controller = c;
      r.push = i;
      r.impulse_n_s = j(rng);
      r.fell = std::abs(r.impulse_n_s) > limit + u(rng);
      r.gait_phase = u(rng);
      const double e0 = std::abs(r.impulse_n_s) * 0.02;
      r.step_excess_energy = {0.001, e0, e0 * 0.4, e0 * 0.2, e0 * 0.1};
      for (int k = 0; k < 100; ++k) r.excess_energy_series.push_back(e0 * std::exp(-k * 0.03));
      for (int k = 0; k < 50; ++k) {
        const double t = k * 0.02;
        r.trajectory.push_back({t, 0.05 + 0.004 * k * (r.impulse_n_s > 0 ? 1 : -1),
                                omega * 0.05 * std::sinh(omega * t * 0.1)});
      }
      rs.push_back(std::move(r));
    }
  }
  return rs;
}

TEST(PushReport, WritesEveryFigureAndASummaryWithTheRequiredKeys) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_push_report_test";
  std::filesystem::remove_all(dir);
  PushReportOptions o;
  o.omega_1_s = 5.0;
  o.alpha_m = 0.03;
  o.delta_m = 0.05;
  const auto result = write_push_report(dir, synthetic_campaign(), o);
  for (const char* f : {"fall_probability.csv", "energy_after_impact.csv", "energy_per_step.csv",
                        "step_efficiency.csv", "learning_curve.csv", "summary.json",
                        "heatmap_open_loop.csv", "heatmap_timing_step_learning.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream js(dir / "summary.json");
  std::stringstream ss;
  ss << js.rdbuf();
  const std::string s = ss.str();
  for (const char* key :
       {"\"controllers\"", "\"open_loop\"", "\"timing\"", "\"timing_step\"",
        "\"timing_step_learning\"", "\"pushes\": 120", "\"falls\"", "\"step_efficiency\"",
        "\"step_efficiency_ci\"", "\"next_step_efficiency\"", "\"two_step_efficiency_ci\"",
        "\"min_fall_impulse_n_s\""})
    EXPECT_NE(s.find(key), std::string::npos) << key;
  // The synthetic steps shrink e by 0.4 then 0.5 (e_1 : e_2 : e_3 = 1 : 0.4 : 0.2): the step after
  // the capture step takes 50 %, both together 80 % (first controller's values).
  const auto number_after = [&](const std::string& key) {
    const auto at = s.find("\"" + key + "\": ");
    return at == std::string::npos ? -1.0 : std::stod(s.substr(at + key.size() + 4));
  };
  EXPECT_NEAR(number_after("step_efficiency"), 0.6, 1e-9);
  EXPECT_NEAR(number_after("next_step_efficiency"), 0.5, 1e-9);
  EXPECT_NEAR(number_after("two_step_efficiency"), 0.8, 1e-9);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(result.png_rendered) << result.png_message;
    for (const char* f : {"fall_probability.png", "heatmap_timing.png", "energy_per_step.png",
                          "step_efficiency.png", "learning_curve.png", "energy_after_impact.png"})
      EXPECT_GT(std::filesystem::file_size(dir / f), 1000u) << f;
  }
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A CSV as its header and rows (blank lines skipped), cells as text.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};
Csv read_csv(const std::filesystem::path& p) {
  Csv csv;
  std::ifstream in(p);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (first)
      csv.header = cells;
    else
      csv.rows.push_back(cells);
    first = false;
  }
  return csv;
}

// 30 pushes of `controller` that did not fall (their energies five values each six times over,
// so the readings are those of the five: ratio of means 0.7, of medians 2/3, median of ratios
// 0.75), the first ten with 2 s energy series, the others with 1 s; and `falls` falls with long
// series.
std::vector<PushRecord> uneven_windows(const std::string& controller, int stood, int falls) {
  const double e0[] = {1, 2, 3, 4, 10}, e1[] = {0.5, 0.5, 3, 1, 1};
  std::vector<PushRecord> rs;
  for (int i = 0; i < stood + falls; ++i) {
    PushRecord r;
    r.controller = controller;
    r.push = i;
    r.impulse_n_s = i < stood ? 2.0 : 8.0;
    r.fell = i >= stood;
    r.step_excess_energy = {0.001, e0[i % 5], e1[i % 5], e1[i % 5] / 2};
    r.excess_energy_series.assign(r.fell ? 300 : (i < 10 ? 200 : 100), 0.01 * (i + 1));
    rs.push_back(std::move(r));
  }
  return rs;
}

TEST(PushReport, EnergyFigureIsCutWhereTooFewPushesContributeAndSaysSo) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_push_report_cut";
  std::filesystem::remove_all(dir);
  PushReportOptions o;
  o.omega_1_s = 5.0;
  auto rs = uneven_windows("timing", 30, 5);
  for (auto& r : uneven_windows("timing_step", 100, 0)) rs.push_back(std::move(r));
  const auto result = write_push_report(dir, rs, o);
  const Csv csv = read_csv(dir / "energy_after_impact.csv");
  ASSERT_EQ(csv.rows.size(), 300u);
  const std::size_t n = csv.column("timing_pushes"), min = csv.column("timing_min_pushes"),
                    med = csv.column("timing_median"), mean = csv.column("timing_mean");
  // timing: 30 stood, so max(20, 7.5) = 20; only the first ten reach past 1 s.
  EXPECT_EQ(csv.rows[99][n], "30");
  EXPECT_EQ(csv.rows[99][min], "20");
  EXPECT_NEAR(std::stod(csv.rows[99][med]), 0.155, 1e-9);
  EXPECT_EQ(csv.rows[100][n], "10");
  EXPECT_EQ(csv.rows[100][med], "NaN");
  EXPECT_EQ(csv.rows[100][mean], "NaN");
  EXPECT_EQ(csv.rows[299][n], "0");
  // timing_step: 100 stood, so 25; 10 pushes reach past 1 s.
  EXPECT_EQ(csv.rows[0][csv.column("timing_step_min_pushes")], "25");
  EXPECT_NE(csv.rows[99][csv.column("timing_step_median")], "NaN");
  EXPECT_EQ(csv.rows[100][csv.column("timing_step_median")], "NaN");
  const std::string gp = read_text(dir / "energy_after_impact.gp");
  EXPECT_NE(gp.find("timing, drawn where >= 20 pushes contribute"), std::string::npos) << gp;
  EXPECT_NE(gp.find("timing_step, drawn where >= 25 pushes contribute"), std::string::npos) << gp;
  // The plotted column is the cut median.
  EXPECT_NE(gp.find("using 1:" + std::to_string(med + 1) + " "), std::string::npos) << gp;

  // A controller with fewer pushes than the floor draws nothing; the plot still renders.
  const auto thin = std::filesystem::temp_directory_path() / "capstep_push_report_thin";
  std::filesystem::remove_all(thin);
  const auto thin_result = write_push_report(thin, uneven_windows("timing", 12, 2), o);
  const Csv t = read_csv(thin / "energy_after_impact.csv");
  for (const auto& row : t.rows) EXPECT_EQ(row[t.column("timing_median")], "NaN");
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(result.png_rendered) << result.png_message;
    EXPECT_TRUE(thin_result.png_rendered) << thin_result.png_message;
    EXPECT_GT(std::filesystem::file_size(thin / "energy_after_impact.png"), 1000u);
  }
}

TEST(PushReport, StepEfficiencyReadingsReachTheCsvTheSummaryAndTheCaller) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_push_report_readings";
  std::filesystem::remove_all(dir);
  PushReportOptions o;
  o.render_png = false;
  const auto result = write_push_report(dir, uneven_windows("timing", 30, 5), o);
  ASSERT_EQ(result.efficiencies.size(), 1u);
  EXPECT_EQ(result.efficiencies[0].controller, "timing");
  EXPECT_NEAR(result.efficiencies[0].capture.ratio_of_medians.value, 1.0 - 1.0 / 3.0, 1e-12);

  const Csv csv = read_csv(dir / "step_efficiency.csv");
  ASSERT_EQ(csv.rows.size(), 1u);
  const auto& row = csv.rows[0];
  EXPECT_EQ(row[csv.column("headline")], "ratio_of_means");
  EXPECT_EQ(row[csv.column("capture_pushes")], "30");
  EXPECT_NEAR(std::stod(row[csv.column("capture_ratio_of_means")]), 0.7, 1e-9);
  EXPECT_NEAR(std::stod(row[csv.column("capture_ratio_of_medians")]), 1.0 - 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(std::stod(row[csv.column("capture_median_of_ratios")]), 0.75, 1e-9);
  EXPECT_LE(std::stod(row[csv.column("capture_median_of_ratios_ci_lo")]), 0.75);
  EXPECT_GE(std::stod(row[csv.column("capture_median_of_ratios_ci_hi")]), 0.75);
  EXPECT_NEAR(std::stod(row[csv.column("next_step_ratio_of_medians")]), 0.5, 1e-9);
  EXPECT_NEAR(std::stod(row[csv.column("two_steps_median_of_ratios")]), 0.875, 1e-9);
  // The figure plots the three capture-step readings: columns 5, 8 and 11.
  EXPECT_EQ(csv.column("capture_ratio_of_means"), 4u);
  EXPECT_EQ(csv.column("capture_ratio_of_medians"), 7u);
  EXPECT_EQ(csv.column("capture_median_of_ratios"), 10u);

  const std::string js = read_text(dir / "summary.json");
  const auto number = [&](const std::string& pattern) {
    std::smatch m;
    if (!std::regex_search(js, m, std::regex(pattern + "(-?[0-9.eE+-]+)"))) return -1e300;
    return std::stod(m[1]);
  };
  EXPECT_NE(js.find("\"capture_step_efficiency\": {\"headline\": \"ratio_of_means\", "
                    "\"pushes\": 30"),
            std::string::npos)
      << js;
  EXPECT_NEAR(number("\"capture_step_efficiency\": \\{.*?\"ratio_of_means\": \\{\"value\": "), 0.7,
              1e-9)
      << js;
  EXPECT_NEAR(number("\"capture_step_efficiency\": \\{.*?\"ratio_of_medians\": \\{\"value\": "),
              1.0 - 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(number("\"capture_step_efficiency\": \\{.*?\"median_of_ratios\": \\{\"value\": "),
              0.75, 1e-9);
  EXPECT_NEAR(
      number("\"two_step_efficiency_readings\": \\{.*?\"ratio_of_medians\": \\{\"value\": "),
      1.0 - 0.5 / 3.0, 1e-9);
  EXPECT_NE(js.find("\"next_step_efficiency_readings\": {\"headline\""), std::string::npos);
  // The earlier keys carry the headline.
  EXPECT_NEAR(number("\"step_efficiency\": "), 0.7, 1e-9);
  EXPECT_NEAR(number("\"step_efficiency_median_per_push\": "), 0.75, 1e-9);

  const Csv lc = read_csv(dir / "learning_curve.csv");
  ASSERT_EQ(lc.rows.size(), 1u);
  EXPECT_NEAR(std::stod(lc.rows[0][lc.column("efficiency")]), 0.7, 1e-9);
  EXPECT_NEAR(std::stod(lc.rows[0][lc.column("ratio_of_medians")]), 1.0 - 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(std::stod(lc.rows[0][lc.column("median_of_ratios")]), 0.75, 1e-9);
}

}  // namespace
}  // namespace capstep::sim
