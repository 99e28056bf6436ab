#include "sim/experiment/push_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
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

}  // namespace
}  // namespace capstep::sim
