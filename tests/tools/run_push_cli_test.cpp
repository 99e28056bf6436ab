// End-to-end: `capstep run` and `capstep push` as a user runs them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& args) {
  Result r;
  const std::string cmd = std::string(CAPSTEP_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1e300;
  return std::stod(m[1]);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d;
}

TEST(ToolsRunCli, ShortRunStandsStepsWithoutFallAllocationOrDroppedRecord) {
  const fs::path out = fresh_dir("capstep_run_cli");
  // timing_step_learning, the main job's controller. This run is paced in real time (not
  // repeatable); in lockstep no controller falls in 6 x 60 s undisturbed (docs/capture_steps.md).
  const Result r = run(
      "run --controller timing_step_learning --duration 6 --no-pushes --no-png --no-status --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string js = read_file(out / "summary.json");
  ASSERT_FALSE(js.empty()) << r.output;
  EXPECT_EQ(json_number(js, "falls"), 0) << js;
  EXPECT_EQ(json_number(js, "loop_allocations_after_warmup"), 0) << js;
  EXPECT_EQ(json_number(js, "log_dropped"), 0) << js;
  EXPECT_EQ(json_number(js, "thermal_holds"), 0) << js;
  EXPECT_GT(json_number(js, "max_servo_temperature_c"), 20.0) << "no servo temperature read: " << js;
  EXPECT_GT(json_number(js, "steps"), 5) << js;
  EXPECT_GT(json_number(js, "log_records"), 5000) << js;
  EXPECT_TRUE(fs::exists(out / "run_log.csv"));
  EXPECT_NE(r.output.find("capstep run summary"), std::string::npos) << r.output;
}

TEST(ToolsRunCli, BadOptionsGiveAClearErrorAndNonZeroExit) {
  const Result a = run("run --controller magic --duration 1");
  EXPECT_NE(a.status, 0);
  EXPECT_NE(a.output.find("open_loop, timing, timing_step or timing_step_learning"),
            std::string::npos)
      << a.output;
  const Result b = run("run --urdf /nonexistent/robot.urdf --duration 1");
  EXPECT_NE(b.status, 0);
  EXPECT_NE(b.output.find("/nonexistent/robot.urdf"), std::string::npos) << b.output;
}

TEST(ToolsPushCli, SmokeRunSerialParallelAndShardsGiveIdenticalRecords) {
  const fs::path par = fresh_dir("capstep_push_par"), ser = fresh_dir("capstep_push_ser");
  const fs::path s1 = fresh_dir("capstep_push_s1"), s2 = fresh_dir("capstep_push_s2");
  const fs::path merged = fresh_dir("capstep_push_merged");
  const std::string common = "push --pushes 3 --settle 1.5 --recovery 2 --seed 5 --no-png ";
  const Result a = run(common + "--jobs 2 --out " + par.string());
  ASSERT_EQ(a.status, 0) << a.output;
  const Result b = run(common + "--serial --out " + ser.string());
  ASSERT_EQ(b.status, 0) << b.output;
  ASSERT_EQ(run(common + "--shard 1/2 --out " + s1.string()).status, 0);
  ASSERT_EQ(run(common + "--shard 2/2 --out " + s2.string()).status, 0);
  const Result m = run("push merge " + s1.string() + " " + s2.string() + " --no-png --out " +
                       merged.string());
  ASSERT_EQ(m.status, 0) << m.output;
  for (const char* c : {"open_loop", "timing", "timing_step", "timing_step_learning"}) {
    const fs::path job = fs::path("jobs") / (std::string(c) + "-run0");
    for (const char* f : {"pushes.csv", "trajectories.csv", "steps.csv"}) {
      const std::string p = read_file(par / job / f);
      EXPECT_FALSE(p.empty()) << job << "/" << f;
      EXPECT_EQ(p, read_file(ser / job / f)) << "parallel and serial differ: " << job << "/" << f;
      const std::string sh = fs::exists(s1 / job / f) ? read_file(s1 / job / f)
                                                      : read_file(s2 / job / f);
      EXPECT_EQ(p, sh) << "sharded run differs: " << job << "/" << f;
    }
  }
  const std::string js = read_file(par / "summary.json");
  EXPECT_EQ(js, read_file(merged / "summary.json"));
  for (const char* key : {"\"open_loop\"", "\"timing\"", "\"timing_step\"",
                          "\"timing_step_learning\"", "\"pushes\": 3", "\"step_efficiency\""})
    EXPECT_NE(js.find(key), std::string::npos) << key << "\n" << js;
}

}  // namespace
