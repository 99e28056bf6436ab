// A run checks before it starts that what it writes at its end can be written: a learner table
// in a folder that does not exist stops the run at once, with the path and the fix, and no time
// is spent running.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>

#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

TEST(ToolsRunCli, LearnerTableInAMissingFolderIsRefusedBeforeTheRun) {
  const auto dir = fresh_path("capstep_run_preflight");
  std::filesystem::create_directories(dir);
  std::string balance = read_text(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  const std::string from = "table: learned_steps.txt";
  const auto pos = balance.find(from);
  ASSERT_NE(pos, std::string::npos);
  balance.replace(pos, from.size(), "table: /nonexistent-capstep-folder/learned_steps.txt");
  const auto cfg = dir / "balance.yaml";
  std::ofstream(cfg) << balance;
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_capstep("run --duration 30 --no-status --no-png --config " + cfg.string() +
                                  " --out " + (dir / "out").string());
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the learner table /nonexistent-capstep-folder/learned_steps.txt: its "
                          "folder /nonexistent-capstep-folder does not exist"),
            std::string::npos)
      << r.output;
  EXPECT_LT(wall_s, 15.0) << "refused only after running";
}

}  // namespace
}  // namespace capstep::test
