// End-to-end: `capstep run` and `capstep push` as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::CliResult;
using capstep::test::fresh_path;
using capstep::test::read_text;
using capstep::test::run_capstep;

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1e300;
  return std::stod(m[1]);
}

TEST(ToolsRunCli, ShortRunStandsStepsWithoutFallAllocationOrDroppedRecord) {
  const fs::path out = fresh_path("capstep_run_cli");
  // timing_step_learning, the main job's controller. This run is paced in real time (not
  // repeatable); in lockstep no controller falls in 6 x 60 s undisturbed (docs/capture_steps.md).
  const CliResult r = run_capstep(
      "run --controller timing_step_learning --duration 6 --no-pushes --no-png --no-status --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string js = read_text(out / "summary.json");
  ASSERT_FALSE(js.empty()) << r.output;
  EXPECT_EQ(json_number(js, "falls"), 0) << js;
  EXPECT_EQ(json_number(js, "loop_allocations_after_warmup"), 0) << js;
  EXPECT_EQ(json_number(js, "log_dropped"), 0) << js;
  EXPECT_EQ(json_number(js, "thermal_holds"), 0) << js;
  EXPECT_GT(json_number(js, "max_servo_temperature_c"), 20.0)
      << "no servo temperature read: " << js;
  EXPECT_GT(json_number(js, "steps"), 5) << js;
  EXPECT_GT(json_number(js, "log_records"), 5000) << js;
  EXPECT_TRUE(fs::exists(out / "run_log.csv"));
  EXPECT_NE(r.output.find("capstep run summary"), std::string::npos) << r.output;
}

TEST(ToolsRunCli, BadOptionsGiveAClearErrorAndNonZeroExit) {
  const CliResult a = run_capstep("run --controller magic --duration 1");
  EXPECT_NE(a.status, 0);
  EXPECT_NE(a.output.find("open_loop, timing, timing_step or timing_step_learning"),
            std::string::npos)
      << a.output;
  const CliResult b = run_capstep("run --urdf /nonexistent/robot.urdf --duration 1");
  EXPECT_NE(b.status, 0);
  EXPECT_NE(b.output.find("/nonexistent/robot.urdf"), std::string::npos) << b.output;
}

TEST(ToolsPushCli, SmokeRunSerialParallelAndShardsGiveIdenticalRecords) {
  const fs::path par = fresh_path("capstep_push_par"), ser = fresh_path("capstep_push_ser");
  const fs::path s1 = fresh_path("capstep_push_s1"), s2 = fresh_path("capstep_push_s2");
  const fs::path merged = fresh_path("capstep_push_merged");
  const std::string common = "push --pushes 3 --settle 1.5 --recovery 2 --seed 5 --no-png ";
  const CliResult a = run_capstep(common + "--jobs 2 --out " + par.string());
  ASSERT_EQ(a.status, 0) << a.output;
  const CliResult b = run_capstep(common + "--serial --out " + ser.string());
  ASSERT_EQ(b.status, 0) << b.output;
  ASSERT_EQ(run_capstep(common + "--shard 1/2 --out " + s1.string()).status, 0);
  ASSERT_EQ(run_capstep(common + "--shard 2/2 --out " + s2.string()).status, 0);
  const CliResult m = run_capstep("push merge " + s1.string() + " " + s2.string() +
                                  " --no-png --out " + merged.string());
  ASSERT_EQ(m.status, 0) << m.output;
  for (const char* c : {"open_loop", "timing", "timing_step", "timing_step_learning"}) {
    const fs::path job = fs::path("jobs") / (std::string(c) + "-run0");
    for (const char* f : {"pushes.csv", "trajectories.csv", "steps.csv"}) {
      const std::string p = read_text(par / job / f);
      EXPECT_FALSE(p.empty()) << job << "/" << f;
      EXPECT_EQ(p, read_text(ser / job / f)) << "parallel and serial differ: " << job << "/" << f;
      const std::string sh =
          fs::exists(s1 / job / f) ? read_text(s1 / job / f) : read_text(s2 / job / f);
      EXPECT_EQ(p, sh) << "sharded run differs: " << job << "/" << f;
    }
  }
  const std::string js = read_text(par / "summary.json");
  EXPECT_EQ(js, read_text(merged / "summary.json"));
  for (const char* key :
       {"\"open_loop\"", "\"timing\"", "\"timing_step\"", "\"timing_step_learning\"",
        "\"pushes\": 3", "\"step_efficiency\"", "\"fall_impulse_50_n_s\"", "\"mean_window_s\""})
    EXPECT_NE(js.find(key), std::string::npos) << key << "\n" << js;
  // The capture step's three readings, in summary.json and in the printed table, the headline
  // marked.
  for (const char* key : {"\"capture_step_efficiency\": {\"headline\": \"ratio_of_means\"",
                          "\"ratio_of_medians\": {\"value\": ",
                          "\"median_of_ratios\": {\"value\": ", "\"two_step_efficiency_readings\""})
    EXPECT_NE(js.find(key), std::string::npos) << key << "\n" << js;
  for (const char* column :
       {"ratio of means*", "ratio of medians", "median of ratios", "* the headline reading"})
    EXPECT_NE(a.output.find(column), std::string::npos) << column << "\n" << a.output;
}

// Rows of a job's pushes.csv as columns (controller,run,push,impulse_n_s,gait_phase,fell,
// time_to_fall_s,energy_dt_s,window_s,recovered).
std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// The next push waits until the robot is back on its undisturbed orbit (the two steps after the
// push calm), at most --max-window. Undisturbed (and --recovery shorter than two steps), every
// window ends within two steps plus the random phase wait; after real pushes some windows wait
// longer, and a window not recovered is max-window long.
TEST(ToolsPushCli, NextPushWaitsUntilTheRobotHasRecovered) {
  constexpr double kRecovery = 0.5, kMaxWindow = 5.0, kStep = 0.431;
  // Undisturbed: two steps after the push to be calm, then at most one step to the drawn phase;
  // undisturbed steps under timing_step run longer than the nominal 2 tau (capstep walk, seed 3,
  // 30 s: median 0.49 s, 90th percentile 0.54 s, 1.25 x 2 tau).
  constexpr double kUndisturbedWindow = 3 * 1.25 * kStep;
  const fs::path calm = fresh_path("capstep_push_calm"), pushed = fresh_path("capstep_push_pushed");
  const std::string common =
      "push --controllers timing_step --pushes 8 --settle 1.5 --recovery 0.5 "
      "--max-window 5 --seed 3 --no-png ";
  ASSERT_EQ(run_capstep(common + "--max-impulse 0 --out " + calm.string()).status, 0);
  const CliResult r = run_capstep(common + "--max-impulse 6 --out " + pushed.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path job = fs::path("jobs") / "timing_step-run0" / "pushes.csv";
  const auto quiet = csv_rows(calm / job);
  ASSERT_EQ(quiet.size(), 8u);
  for (const auto& c : quiet) {
    ASSERT_EQ(c.size(), 10u);
    EXPECT_EQ(c[5], "0") << "fell without a push";
    EXPECT_EQ(c[9], "1") << "undisturbed but not recovered, push " << c[2];
    EXPECT_GE(std::stod(c[8]), kRecovery - 1e-6);
    EXPECT_LE(std::stod(c[8]), kUndisturbedWindow) << "waited though undisturbed, push " << c[2];
  }
  int waited = 0;
  for (const auto& c : csv_rows(pushed / job)) {
    ASSERT_EQ(c.size(), 10u);
    if (c[5] == "1") continue;
    const double w = std::stod(c[8]);
    EXPECT_GE(w, kRecovery - 1e-6);
    EXPECT_LE(w, kMaxWindow + 2 * kStep + 0.01);  // the phase wait: at most two nominal steps
    if (c[9] == "0") {
      EXPECT_GE(w, kMaxWindow - 1e-6) << "push " << c[2];
    }
    waited += w > kUndisturbedWindow ? 1 : 0;
  }
  EXPECT_GT(waited, 0) << "no push waited for the robot to recover";
  const std::string js = read_text(pushed / "summary.json");
  EXPECT_GT(json_number(js, "mean_window_s"), kRecovery) << js;
  EXPECT_GE(json_number(js, "unrecovered_windows"), 0) << js;
}

// Pushes land at a gait phase drawn uniformly: the phases a feedback controller's pushes hit
// are uniform (Kolmogorov-Smirnov distance below the 1 % critical value 1.63 / sqrt(n)), although
// its gait does not run through the step at a constant rate. A uniformly random time instead
// gave D = 0.175 here (limit 0.129) (46 / 86 / 28 pushes in the thirds of the step), and
// timing_step 20 / 32 / 48 % over a 1600-push campaign.
TEST(ToolsPushCli, PushesHitEveryPartOfTheStepEquallyOften) {
  const fs::path out = fresh_path("capstep_push_phase");
  const CliResult r = run_capstep(
      "push --controllers timing_step --pushes 160 --settle 1.5 --recovery 0.5 "
      "--max-window 3 --max-impulse 0 --seed 5 --no-png --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<double> phase;
  for (const auto& c : csv_rows(out / "jobs" / "timing_step-run0" / "pushes.csv")) {
    ASSERT_EQ(c.size(), 10u);
    phase.push_back(std::stod(c[4]));
  }
  ASSERT_EQ(phase.size(), 160u);
  std::sort(phase.begin(), phase.end());
  double d = 0.0;
  const double n = static_cast<double>(phase.size());
  for (std::size_t i = 0; i < phase.size(); ++i) {
    d = std::max({d, std::abs(phase[i] - i / n), std::abs((i + 1) / n - phase[i])});
  }
  EXPECT_LT(d, 1.63 / std::sqrt(n)) << "pushes are not uniform over the gait phase";
}

}  // namespace
