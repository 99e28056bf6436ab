// `capstep run` summary: the step efficiency comes from the simulation's ground truth of the
// lateral CoM state on the embedded simulation (as `capstep push` measures it) and from the
// controller's estimate where there is no ground truth (hil), each labelled.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "control/balance/balance_config.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "sim/experiment/push_analysis.hpp"
#include "sim/experiment/push_segmenter.hpp"
#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::read_text;

std::string run(const std::string& args, int* status) {
  const capstep::test::CliResult r = capstep::test::run_capstep(args);
  *status = r.status;
  return r.output;
}

std::string json_field(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (\"[^\"]*\"|[^,\\n}]+)");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::string(m[1]) : std::string("<missing>");
}

/// run_log.csv as columns by header name.
std::map<std::string, std::vector<double>> read_run_log(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string f; std::getline(ls, f, ',') && i < names.size(); ++i)
      cols[names[i]].push_back(std::strtod(f.c_str(), nullptr));
  }
  return cols;
}

/// The capture-step efficiency of the run, segmenting the logged records the way the robot
/// process does, on the columns `y` and `ydot` of the log.
capstep::sim::StepEfficiency efficiency_from_log(std::map<std::string, std::vector<double>>& log,
                                                 const std::string& y, const std::string& ydot) {
  using namespace capstep;
  const control::BalanceConfig bc =
      control::load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  sim::PushSegmenter seg({bc.controller.omega, bc.controller.alpha, 3.0, 0.01, 0.005});
  std::vector<sim::PushRecord> records;
  bool prev_exchanged = false;
  int push = 0;
  for (std::size_t i = 0; i < log["t_s"].size(); ++i) {
    const auto flags = static_cast<unsigned>(log["flags"][i]);
    const double t = log["t_s"][i];
    if (flags & control::kCyclePushed)
      seg.on_push(t, log["push_n_s"][i], log["phase"][i], "run", 0, push++);
    if (flags & control::kCycleWalking)
      seg.on_cycle(
          {t, log[y][i], log[ydot][i], static_cast<int>(log["support_sign"][i]), prev_exchanged});
    prev_exchanged = (flags & control::kCycleExchanged) != 0;
    if (flags & control::kCycleFell) {
      seg.on_fall(t);
      seg.on_reset();
    }
    if (auto done = seg.take_finished()) records.push_back(std::move(*done));
  }
  return sim::step_efficiency(records, sim::kCaptureStep);
}

TEST(ToolsRunEfficiency, SimSummaryMeasuresStepEfficiencyOnTheGroundTruth) {
  const fs::path out = fs::temp_directory_path() / "capstep_run_truth";
  fs::remove_all(out);
  // Small pushes, so the pushes are recovered: the first comes 6.5..8.5 s in, the window is 3 s.
  // The run is paced in real time, and on a loaded host a late loop can make the robot fall
  // before or after its push (a stale joint reading, then a backward fall): then there is no
  // recovered push to measure, and the run is repeated (at most three runs). So is a run whose
  // logger fell behind the loop (records dropped from the ring): its CSV lacks cycles the
  // summary measured, and the recount below could not match.
  int status = -1;
  std::string output, js;
  for (int attempt = 0; attempt < 3; ++attempt) {
    fs::remove_all(out);
    output = run("run --controller timing_step --duration 12 --stand 0.5 --max-impulse 3 --seed 2 "
                 "--no-png --no-status --no-learner-file --out " +
                     out.string(),
                 &status);
    ASSERT_EQ(status, 0) << output;
    js = read_text(out / "summary.json");
    if (json_field(js, "step_efficiency_pushes") != "0" && json_field(js, "log_dropped") == "0")
      break;
  }
  ASSERT_EQ(json_field(js, "log_dropped"), "0") << "the logger dropped records in every run";
  EXPECT_EQ(json_field(js, "step_efficiency_source"), "\"ground_truth\"") << js;
  EXPECT_NE(output.find("pushes; on the ground truth)"), std::string::npos) << output;
  EXPECT_EQ(json_field(js, "loop_allocations_after_warmup"), "0") << "reading the truth allocates";
  const int pushes = std::stoi(json_field(js, "step_efficiency_pushes"));
  ASSERT_GE(pushes, 1) << "no recovered push to measure: " << js;
  const double reported = std::stod(json_field(js, "step_efficiency"));

  auto log = read_run_log(out / "run_log.csv");
  ASSERT_FALSE(log["true_y_m"].empty());
  for (double v : log["true_y_m"]) ASSERT_TRUE(std::isfinite(v)) << "a cycle without ground truth";
  const capstep::sim::StepEfficiency truth = efficiency_from_log(log, "true_y_m", "true_ydot_m_s");
  const capstep::sim::StepEfficiency estimate = efficiency_from_log(log, "y_m", "ydot_m_s");
  EXPECT_EQ(truth.pushes, pushes);
  // The summary prints 6 significant digits; the log's values are rounded to 1 ns and 1 nm.
  const double tol = 1e-4 * std::max(1.0, std::abs(reported));
  EXPECT_NEAR(truth.mean, reported, tol) << "the summary is not the ground-truth figure";
  EXPECT_GT(std::abs(estimate.mean - reported), 10 * tol)
      << "the estimate gives the same figure: the test cannot tell the sources apart";
}

TEST(ToolsRunEfficiency, HilSummaryLabelsTheEstimate) {
  const fs::path out = fs::temp_directory_path() / "capstep_run_hil_estimate";
  fs::remove_all(out);
  int status = -1;
  const std::string output =
      run("run --hw hil --duration 3 --no-png --no-status --no-learner-file --out " + out.string(),
          &status);
  ASSERT_EQ(status, 0) << output;
  const std::string js = read_text(out / "summary.json");
  EXPECT_EQ(json_field(js, "step_efficiency_source"), "\"estimate\"") << js;
  EXPECT_NE(output.find("on the estimate)"), std::string::npos) << output;
  auto log = read_run_log(out / "run_log.csv");
  ASSERT_FALSE(log["true_y_m"].empty());
  EXPECT_TRUE(std::isnan(log["true_y_m"].front())) << "hil has no ground truth to log";
}

}  // namespace
