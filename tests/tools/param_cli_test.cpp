// Live parameters end to end: while `capstep run` steps open-loop, `capstep param` lists and reads
// the balance parameters, a value the config's rules refuse is a clear error that changes
// nothing, an accepted one is used by the loop from its next cycle (the commanded step time jumps
// in the cycle flagged kCycleParamsApplied, and run.mcap has the /events message), `save` writes
// the changed YAML with its comments, and the loop still allocates nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::CliResult;
using capstep::test::fresh_path;
using capstep::test::read_text;
using capstep::test::run_capstep;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

TEST(ParamCli, AChangeIsCheckedAppliedAtACycleLoggedAndSaved) {
  const fs::path out = fresh_path("capstep-param-run");
  const std::string sock = " --socket " + (out / "param.sock").string();
  CliResult run;
  std::thread runner([&] {
    run = run_capstep(
        "run --controller open_loop --no-pushes --duration 5 --no-png --no-status "
        "--no-learner-file --out " +
        out.string());
  });
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "param.sock") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(out / "param.sock")) << "no socket";
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));  // stepping by now (stand 1 s)

  const CliResult list = run_capstep("param list" + sock);
  EXPECT_EQ(list.status, 0) << list.output;
  EXPECT_NE(list.output.find("controller.open_loop_step_time 0.43\n"), std::string::npos)
      << list.output;
  EXPECT_NE(list.output.find("gait.step_height "), std::string::npos) << list.output;

  const CliResult bad = run_capstep("param set controller.open_loop_step_time 99" + sock);
  EXPECT_NE(bad.status, 0) << bad.output;
  EXPECT_NE(bad.output.find("controller.open_loop_step_time = 99 rejected"), std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("balance.yaml:"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("nothing changed"), std::string::npos) << bad.output;
  const CliResult grid = run_capstep("param set learner.y_nodes 5" + sock);
  EXPECT_NE(grid.status, 0);
  EXPECT_NE(grid.output.find("read at start only"), std::string::npos) << grid.output;
  EXPECT_NE(run_capstep("param set controller.open_loop_step_time 0.5x" + sock).status, 0);
  EXPECT_EQ(run_capstep("param get controller.open_loop_step_time" + sock).output,
            "ok controller.open_loop_step_time 0.43\n");

  const CliResult set = run_capstep("param set controller.open_loop_step_time 0.6" + sock);
  EXPECT_EQ(set.status, 0) << set.output;
  EXPECT_EQ(run_capstep("param get controller.open_loop_step_time" + sock).output,
            "ok controller.open_loop_step_time 0.6\n");
  const fs::path saved = out / "balance_saved.yaml";
  EXPECT_EQ(run_capstep("param save " + saved.string() + sock).status, 0);
  runner.join();
  ASSERT_EQ(run.status, 0) << run.output;
  const std::string yaml = read_text(saved);
  EXPECT_NE(yaml.find("open_loop_step_time: 0.6 "), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# s, step duration of the open-loop gait"), std::string::npos);
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["loop_allocations_after_warmup"], 0);

  const fs::path csv = out / "csv";
  ASSERT_EQ(run_capstep("log csv " + (out / "run.mcap").string() + " --out " + csv.string()).status,
            0);
  EXPECT_NE(read_text(csv / "events.csv")
                .find("parameter,controller.open_loop_step_time = 0.6 (was 0.43)"),
            std::string::npos)
      << read_text(csv / "events.csv");
  // T = open_loop_step_time - time in step: +0.17 s in the flagged cycle, steps of 0.6 s after.
  std::istringstream rows(read_text(csv / "cycle.csv"));
  std::string line;
  std::getline(rows, line);
  const std::vector<std::string> head = split(line);
  auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const std::size_t T = col("T_s"), flags = col("flags");
  double prev_T = 0.0, max_before = 0.0, max_after = 0.0;
  int applied = 0;
  while (std::getline(rows, line)) {
    const std::vector<std::string> c = split(line);
    const double t = std::stod(c[T]);
    if ((std::stoul(c[flags]) & (1U << 12)) != 0) {
      ++applied;
      EXPECT_NEAR(t - prev_T, 0.6 - 0.43, 0.003) << "the cycle after the change";
    }
    (applied == 0 ? max_before : max_after) = std::max(applied == 0 ? max_before : max_after, t);
    prev_T = t;
  }
  EXPECT_EQ(applied, 1);
  EXPECT_LE(max_before, 0.4301);
  EXPECT_GE(max_after, 0.59);
}

TEST(ParamCli, NoRunningProcessIsAClearError) {
  const CliResult r = run_capstep("param list --socket /nonexistent-capstep/param.sock");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("cannot connect to /nonexistent-capstep/param.sock"), std::string::npos)
      << r.output;
}

}  // namespace
