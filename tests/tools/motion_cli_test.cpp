// `capstep motion check` accepts every shipped motion and names file, line, key and fix for a bad
// one (exit 2); `capstep motion play` plays a shipped motion in the simulation and says how it
// ended, and refuses the hardware it cannot play on yet.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

TEST(MotionCli, CheckAcceptsAShippedMotionAndReportsItsKeyframes) {
  const CliResult r = run_capstep("motion check sit_down");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 keyframes, 20 joints"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("keyframe 0 (line "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ok: "), std::string::npos) << r.output;
}

TEST(MotionCli, CheckNamesTheFileLineAndKeyOfABadMotion) {
  const auto path = fresh_path("capstep_bad_motion.yaml");
  std::ofstream(path) << "keyframes:\n"
                         "  - duration_s: 1.0\n"
                         "    joints_deg: {left_knee: 40, left_kneee: 10}\n";
  const CliResult r = run_capstep("motion check " + path.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path.string() +
                          ":3: keyframes[0].joints_deg.left_kneee: the model has no actuated "
                          "joint 'left_kneee'"),
            std::string::npos)
      << r.output;
  std::ofstream(path) << "keyframes:\n  - duration_s: 1.0\n    joints_deg: {left_knee: 200}\n";
  const CliResult limit = run_capstep("motion check " + path.string());
  EXPECT_EQ(limit.status, 2) << limit.output;
  EXPECT_NE(limit.output.find(":3: keyframes[0].joints_deg.left_knee: value 200 out of range"),
            std::string::npos)
      << limit.output;
}

TEST(MotionCli, PlaySitDownThenReportsTheEnd) {
  const CliResult r = run_capstep("motion play sit_down --hw sim --seed 3");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("motion sit_down from standing (seed 3): played 2.000 s"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" 0 other contact points"), std::string::npos) << r.output;
  const CliResult up = run_capstep("motion play stand_up --hw sim");
  EXPECT_EQ(up.status, 0) << up.output;
  EXPECT_NE(up.output.find("standing: yes"), std::string::npos) << up.output;
}

TEST(MotionCli, PlayOnDevicesRefusesALyingStartAndRealWithoutAHardwareFile) {
  const CliResult lying = run_capstep("motion play sit_down --hw hil --from prone");
  EXPECT_EQ(lying.status, 2) << lying.output;
  EXPECT_NE(lying.output.find("--from prone: only --hw sim places the robot lying"),
            std::string::npos)
      << lying.output;
  const CliResult real = run_capstep("motion play sit_down --hw real");
  EXPECT_EQ(real.status, 2) << real.output;
  EXPECT_NE(real.output.find("--hw real needs --hardware FILE"), std::string::npos)
      << real.output;
}

}  // namespace
}  // namespace capstep::test

namespace capstep::test {
namespace {

double json_value(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const auto at = json.find(k);
  return at == std::string::npos ? -1e300 : std::stod(json.substr(at + k.size()));
}

// `capstep run --fall-protect` on the simulation: pushes hard enough to tip the robot over are
// seen as falls before the simulation's fall detection, the protective pose is taken, the robot
// is reset as before, and the loop still allocates nothing.
TEST(MotionCli, RunWithFallProtectionSeesTheFallsEarly) {
  const auto out = fresh_path("capstep_run_fall_protect");
  const CliResult r = run_capstep(
      "run --duration 12 --fall-protect --max-impulse 30 --seed 2 --no-png --no-status --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string js = read_text(out / "summary.json");
  ASSERT_GE(json_value(js, "falls"), 1) << js;
  EXPECT_GE(json_value(js, "falls_seen_early"), 1) << js;
  EXPECT_GT(json_value(js, "mean_fall_warning_s"), 0.0) << js;
  EXPECT_EQ(json_value(js, "loop_allocations_after_warmup"), 0) << js;
  EXPECT_NE(r.output.find("fall protection"), std::string::npos) << r.output;
}

// With get-ups given (here stand_up, as a stand-in: the demo's lateral pushes mostly leave the
// robot on a side, where the recovery gives up), every fall ends either in a get-up or in the
// reset, the summary counts both, and the loop still allocates nothing.
TEST(MotionCli, RunWithGetUpsCountsGetUpsAndResets) {
  const auto out = fresh_path("capstep_run_getup");
  const std::string stand_up = std::string(CAPSTEP_SOURCE_DIR) + "/motions/stand_up.yaml";
  const CliResult r =
      run_capstep("run --duration 12 --fall-protect --max-impulse 30 --seed 2 --no-png "
                  "--no-status --getup-prone " + stand_up + " --getup-supine " + stand_up +
                  " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string js = read_text(out / "summary.json");
  const double falls = json_value(js, "falls");
  ASSERT_GE(falls, 1) << js;
  EXPECT_EQ(json_value(js, "getups") + json_value(js, "resets"), falls) << js;
  EXPECT_GE(json_value(js, "getup_attempts"), json_value(js, "getups")) << js;
  EXPECT_EQ(json_value(js, "loop_allocations_after_warmup"), 0) << js;
  EXPECT_NE(r.output.find("get-ups             "), std::string::npos) << r.output;

  const CliResult alone = run_capstep("run --duration 1 --getup-prone " + stand_up);
  EXPECT_EQ(alone.status, 2) << alone.output;
  EXPECT_NE(alone.output.find("--getup-prone/--getup-supine need --fall-protect"),
            std::string::npos)
      << alone.output;
}

}  // namespace
}  // namespace capstep::test
