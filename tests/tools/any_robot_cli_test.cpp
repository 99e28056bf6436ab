// From a URDF to a stepping robot, as docs/your-robot.md tells a new user: on the second robot
// (tests/models), `capstep init`, then `capstep identify` (alpha, delta and the pendulum constant
// written into the new balance config), then `capstep run --duration 30 --no-pushes` with the
// written files: it stands, steps and does not fall.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/models/kidsize_paths.hpp"
#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

namespace fs = std::filesystem;

long json_int(const std::string& json, const std::string& key) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(json, m, std::regex("\"" + key + "\": ([0-9]+)"))) << key << json;
  return m.empty() ? -1 : std::stol(m[1]);
}

TEST(AnyRobotCli, InitIdentifyThenRunStepsWithoutFalling) {
  const fs::path dir = fresh_path("capstep_any_robot");
  const fs::path cfg = dir / "config";
  const CliResult init = run_capstep("init --urdf " + kKidsizeUrdf + " --out " + cfg.string());
  ASSERT_EQ(init.status, 0) << init.output;
  const std::string files =
      " --urdf " + kKidsizeUrdf + " --robot-config " + (cfg / "robot.yaml").string() +
      " --config " + (cfg / "balance.yaml").string() + " --actuation-config " +
      (cfg / "actuation.yaml").string() + " --sim-config " + (cfg / "sim.yaml").string();
  const CliResult id = run_capstep("identify --duration 20" + files);
  ASSERT_EQ(id.status, 0) << id.output;
  EXPECT_NE(id.output.find("wrote alpha = "), std::string::npos) << id.output;
  std::printf("%s", id.output.c_str());
  const CliResult run = run_capstep("run --duration 30 --no-pushes --no-status --no-png" + files +
                                    " --out " + (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.output;
  const std::string summary = read_text(dir / "run" / "summary.json");
  std::printf("%s", summary.c_str());
  EXPECT_EQ(json_int(summary, "falls"), 0) << summary;
  EXPECT_GT(json_int(summary, "steps"), 30) << summary;  // ~3 steps/s once it walks
}

}  // namespace
}  // namespace capstep::test
