// End-to-end: `capstep run` on the embedded simulation with the localization thread, through the
// start-up a robot uses. The robot is put down at a known field pose, stands and steps; the
// published pose must end within 0.3 m and 10 deg of the truth, the compass fed to the filter must
// be the attitude estimator's heading, and neither the loop nor the filter may allocate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::CliResult;
using capstep::test::read_text;
using capstep::test::run_capstep;
using capstep::test::unique_temp_dir;
using nlohmann::json;

double wrap_deg(double a) { return std::remainder(a, 360.0); }

/// The shipped config `name` with `from` replaced by `to`, written into `dir`.
fs::path edited_config(const fs::path& dir, const std::string& name,
                       const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read_text(fs::path(CAPSTEP_SOURCE_DIR) / "config" / name);
  for (const auto& [from, to] : edits) {
    const std::string before = text;
    text = std::regex_replace(text, std::regex(from), to);
    EXPECT_NE(text, before) << name << ": no " << from;
  }
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

json run_localized(const fs::path& out, const std::string& extra) {
  const CliResult r = run_capstep(
      "run --duration 5 --no-pushes --no-png --no-status --no-mcap "
      "--no-params --out " +
      (out / "run").string() + " " + extra);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("localization error"), std::string::npos) << r.output;
  const std::string text = read_text(out / "run" / "summary.json");
  if (text.empty()) return json();
  return json::parse(text);
}

void expect_localized(const json& s) {
  ASSERT_TRUE(s.contains("localization")) << s.dump();
  const json& l = s["localization"];
  ASSERT_TRUE(l.is_object()) << s.dump();
  EXPECT_EQ(s["falls"], 0) << s.dump();
  EXPECT_EQ(s["loop_allocations_after_warmup"], 0) << "the localization reached the loop";
  EXPECT_TRUE(l["vision"]);
  EXPECT_TRUE(l["has_estimate"]);
  EXPECT_EQ(l["worker_allocations"], 0) << l.dump();
  EXPECT_EQ(l["dropped"], 0) << l.dump();
  EXPECT_GE(l["updates"].get<int>(), 30) << l.dump();  // 10 Hz over most of the 5 s
  EXPECT_GT(l["detections"].get<int>(), 30) << l.dump();
  EXPECT_LT(l["error_m"].get<double>(), 0.3) << l.dump();
  EXPECT_LT(l["error_deg"].get<double>(), 10.0) << l.dump();
  EXPECT_GE(l["modes"].get<int>(), 1) << l.dump();
}

TEST(RunLocalization, ThePublishedPoseEndsOnTheTruthFromTheStartPose) {
  const fs::path dir = unique_temp_dir("capstep-run-localization");
  ASSERT_FALSE(dir.empty());
  const json s = run_localized(dir, "");
  expect_localized(s);
  // The shipped start pose (config/localization_run.yaml); stepping on the spot keeps it close.
  const json& truth = s["localization"]["truth"];
  EXPECT_NEAR(truth["x_m"].get<double>(), -1.5, 0.3) << truth.dump();
  EXPECT_NEAR(truth["y_m"].get<double>(), -2.0, 0.3) << truth.dump();
  fs::remove_all(dir);
}

TEST(RunLocalization, TheCompassIsTheEstimatorsHeadingMappedThroughTheFieldHeading) {
  const fs::path dir = unique_temp_dir("capstep-run-compass");
  ASSERT_FALSE(dir.empty());
  const fs::path loc = edited_config(dir, "localization.yaml",
                                     {{"field_heading_deg: 0.0", "field_heading_deg: 40.0"},
                                      {"declination_deg: 0.0", "declination_deg: 2.0"}});
  const fs::path run = edited_config(dir, "localization_run.yaml",
                                     {{"x_m: -1.5", "x_m: 2.0"},
                                      {"y_m: -2.0", "y_m: 1.0"},
                                      {"theta_deg: 90.0", "theta_deg: -135.0"},
                                      // Known only roughly: the detections and the compass
                                      // must find the pose.
                                      {"sigma_xy_m: 0.3", "sigma_xy_m: 1.0"},
                                      {"sigma_theta_deg: 15.0", "sigma_theta_deg: 60.0"}});
  const json s = run_localized(
      dir, "--localization-config " + loc.string() + " --localization-run-config " + run.string());
  expect_localized(s);
  const json& l = s["localization"];
  ASSERT_TRUE(l["compass_valid"]) << l.dump();
  // The reading is the estimator's heading itself, not a simulated compass ...
  EXPECT_EQ(l["compass_heading_deg"], l["estimator_heading_deg"]) << l.dump();
  // ... and mapped through the field's heading and the declination it is the robot's heading on
  // the field: theta = heading - 40 + 2.
  const double heading = l["estimator_heading_deg"].get<double>();
  EXPECT_NEAR(wrap_deg(l["compass_theta_deg"].get<double>() - (heading - 40.0 + 2.0)), 0.0, 1e-3)
      << l.dump();
  EXPECT_NEAR(wrap_deg(heading - 38.0 - l["truth"]["theta_deg"].get<double>()), 0.0, 5.0)
      << l.dump();
  EXPECT_NEAR(wrap_deg(l["truth"]["theta_deg"].get<double>() + 135.0), 0.0, 5.0) << l.dump();
  fs::remove_all(dir);
}

TEST(RunLocalization, ContradictingFlagsAndABadRunConfigAreClearErrors) {
  const CliResult both = run_capstep("run --duration 1 --localize --no-localize");
  EXPECT_EQ(both.status, 2) << both.output;
  EXPECT_NE(both.output.find("--localize and --no-localize contradict"), std::string::npos)
      << both.output;
  const fs::path dir = unique_temp_dir("capstep-run-bad-localization");
  ASSERT_FALSE(dir.empty());
  const fs::path run =
      edited_config(dir, "localization_run.yaml", {{"rate_hz: 10.0", "rate_hz: -1"}});
  const CliResult bad = run_capstep("run --duration 1 --localization-run-config " + run.string());
  EXPECT_NE(bad.status, 0) << bad.output;
  EXPECT_NE(bad.output.find(run.string() + ":7: rate_hz: value -1 out of range"), std::string::npos)
      << bad.output;
  fs::remove_all(dir);
}

}  // namespace
