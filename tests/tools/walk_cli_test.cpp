// End to end: `capstep walk` on the simulated robot: a short undisturbed walk per controller, the
// table, the CSV and the exit code; and a fall is reported with exit 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::fresh_path;
using capstep::test::read_text;
using capstep::test::run_capstep;

TEST(WalkCli, ShortWalksStandReportHeatAndWriteOneRowPerRun) {
  const fs::path csv = fresh_path("capstep_walk.csv");
  const auto r = run_capstep("walk --controllers open_loop timing_step --seeds 1,2 --duration 6 "
                             "--csv " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 falls in 4 runs"), std::string::npos) << r.output;
  // One table row per run: controller, seed, "no", steps, the hottest servo in C.
  const std::regex row("\n(open_loop|timing_step) +[12] +no +([0-9]+) +([0-9.]+) C ");
  int rows = 0;
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), row);
       it != std::sregex_iterator(); ++it) {
    ++rows;
    EXPECT_GT(std::stoi((*it)[2]), 8) << "steps in 6 s";
    EXPECT_GE(std::stod((*it)[3]), 25.0) << "at least the ambient temperature";
  }
  EXPECT_EQ(rows, 4) << r.output;
  const std::string text = read_text(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5) << text;  // header + 4 runs
  EXPECT_EQ(text.rfind("controller,seed,duration_s,fell,", 0), 0u) << text;
}

TEST(WalkCli, AFallIsExitThree) {
  // Steps far wider than the gait can swing: the open loop tips over within seconds.
  const std::string shipped = read_text(fs::path(CAPSTEP_SOURCE_DIR) / "config/balance.yaml");
  const fs::path cfg = fresh_path("capstep_walk_fall.yaml");
  std::ofstream(cfg) << std::regex_replace(shipped, std::regex("\n  nominal_step_size: [^ \n]+"),
                                           "\n  nominal_step_size: 0.35",
                                           std::regex_constants::format_first_only);
  const auto r = run_capstep("walk --controllers open_loop --seeds 1 --duration 6 --config " +
                             cfg.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("after "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 falls in 1 runs"), std::string::npos) << r.output;
}

// The variant robot kept in config/variants (docs/capture_steps.md) still loads and walks.
TEST(WalkCli, TheStrongHipLipVariantLoadsAndWalks) {
  const std::string v = std::string(CAPSTEP_SOURCE_DIR) + "/config/variants/strong_hips_lip/";
  const auto r = run_capstep("walk --controllers timing_step --seeds 1 --duration 4 --robot-config " +
                             v + "robot.yaml --config " + v + "balance.yaml --actuation-config " +
                             v + "actuation.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 falls in 1 runs"), std::string::npos) << r.output;
}

// The pendulum variant is identified as one: identify's whole-step fit on it finds C > 0 with
// R^2 >= 0.8, and it walks.
TEST(WalkCli, ThePendulumAnkleVariantIsAPendulumAndWalks) {
  const std::string v = std::string(CAPSTEP_SOURCE_DIR) + "/config/variants/pendulum_ankle/";
  const std::string files = " --robot-config " + v + "robot.yaml --config " + v +
                            "balance.yaml --actuation-config " + v + "actuation.yaml";
  const auto w = run_capstep("walk --controllers timing_step --seeds 1 --duration 4" + files);
  EXPECT_EQ(w.status, 0) << w.output;
  EXPECT_NE(w.output.find("0 falls in 1 runs"), std::string::npos) << w.output;
  const auto id = run_capstep("identify --dry-run --duration 10 --skip-steps 4" + files);
  ASSERT_EQ(id.status, 0) << id.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(id.output, m,
                                std::regex("whole steps: C = ([-+0-9.]+) 1/s\\^2, p = [-0-9.]+ m, "
                                           "R\\^2 = ([0-9.]+)")))
      << id.output;
  EXPECT_GT(std::stod(m[1]), 0.0) << id.output;
  EXPECT_GE(std::stod(m[2]), 0.8) << id.output;
}

TEST(WalkCli, ATraceNeedsOneRun) {
  const auto r = run_capstep("walk --seeds 1,2 --duration 2 --trace " +
                             fresh_path("capstep_walk_trace.csv").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("one trace per run"), std::string::npos) << r.output;
}

}  // namespace
