// End to end: `capstep identify` on the simulated robot, as a user runs it on a copy of the
// balance config: what it writes, what it refuses to write, a fall, and the step-size sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "control/balance/balance_config.hpp"
#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::fresh_path;
using capstep::test::read_text;
using capstep::test::run_capstep;

// The shipped balance config with `key: value` of the controller section replaced.
fs::path config_copy(const std::string& name, const std::string& key, const std::string& value) {
  const std::string shipped = read_text(fs::path(CAPSTEP_SOURCE_DIR) / "config/balance.yaml");
  const std::regex line("\n  " + key + ": [^ \n]+");
  EXPECT_TRUE(std::regex_search(shipped, line)) << key;
  const fs::path p = fresh_path(name);
  std::ofstream(p) << std::regex_replace(shipped, line, "\n  " + key + ": " + value,
                                         std::regex_constants::format_first_only);
  return p;
}

// "wrote alpha = A, delta = D to ..."
bool written_values(const std::string& out, double* alpha, double* delta) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex("wrote alpha = ([0-9.]+), delta = ([0-9.]+)")))
    return false;
  *alpha = std::stod(m[1]);
  *delta = std::stod(m[2]);
  return true;
}

const std::string kShort = " --duration 8 --skip-steps 4";

TEST(IdentifyCli, WritesAlphaAndDeltaIntoTheConfigAndKeepsEverythingElse) {
  // The step limits down to the feet's width (the narrowest the model check allows); the open
  // loop's feet land 0.119-0.120 m apart, about at it, so --force writes whatever 2 delta is.
  const fs::path cfg = config_copy("capstep_identify_write.yaml", "min_step_size", "0.12");
  const std::string before = read_text(cfg);
  const auto r = run_capstep("identify" + kShort + " --force --config " + cfg.string());
  ASSERT_EQ(r.status, 0) << r.output;
  double alpha = 0, delta = 0;
  ASSERT_TRUE(written_values(r.output, &alpha, &delta)) << r.output;
  EXPECT_GT(delta, alpha);
  // Where the feet landed: a real distance between two 0.12 m wide soles, about 2 delta.
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.output, m, std::regex("landing: +[0-9]+ steps, feet ([0-9.]+) m")))
      << r.output;
  EXPECT_GT(std::stod(m[1]), 0.08);
  EXPECT_LT(std::stod(m[1]), 0.20);
  EXPECT_NEAR(std::stod(m[1]), 2 * delta, 0.03);
  const capstep::control::BalanceConfig c = capstep::control::load_balance_config(cfg.string());
  EXPECT_NEAR(c.controller.alpha, alpha, 5e-5);
  EXPECT_NEAR(c.controller.delta, delta, 5e-5);
  // C is written beside them: the fitted C where the fit found a pendulum, else 0.
  EXPECT_GE(c.controller.identified_c, 0.0);
  EXPECT_NE(r.output.find("identified_c = "), std::string::npos) << r.output;
  // Only the four values changed: every other line, comments included, is as it was.
  const std::regex values("\n  (alpha|delta|identified_c|identified_pivot): [^ \n]+ *");
  EXPECT_EQ(std::regex_replace(read_text(cfg), values, "\n  $1: X"),
            std::regex_replace(before, values, "\n  $1: X"));
}

TEST(IdentifyCli, RefusesAnOrbitOutsideTheStepLimitsUnlessForced) {
  // 2 delta of the robot's orbit (~0.12 m) lies well below this minimal step (the nominal one).
  const fs::path cfg = config_copy("capstep_identify_refuse.yaml", "min_step_size", "0.16");
  const std::string before = read_text(cfg);
  const auto r = run_capstep("identify" + kShort + " --config " + cfg.string());
  EXPECT_EQ(r.status, 5) << r.output;
  EXPECT_NE(r.output.find("min_step_size"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Nothing written"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(cfg), before);
  const auto dry = run_capstep("identify" + kShort + " --dry-run --config " + cfg.string());
  EXPECT_EQ(dry.status, 0) << dry.output;
  EXPECT_EQ(read_text(cfg), before);
  const auto forced = run_capstep("identify" + kShort + " --force --config " + cfg.string());
  ASSERT_EQ(forced.status, 0) << forced.output;
  double alpha = 0, delta = 0;
  ASSERT_TRUE(written_values(forced.output, &alpha, &delta)) << forced.output;
  EXPECT_NEAR(capstep::control::load_balance_config(cfg.string()).controller.delta, delta, 5e-5);
}

TEST(IdentifyCli, AFallIsExitThreeAndLeavesTheConfigAlone) {
  // Steps far wider than this gait can swing: it tips over within 2 s.
  const fs::path cfg = config_copy("capstep_identify_fall.yaml", "nominal_step_size", "0.35");
  const std::string before = read_text(cfg);
  const auto r = run_capstep("identify" + kShort + " --config " + cfg.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("fell after"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(cfg), before);
}

TEST(IdentifyCli, StepSizeSweepFitsLandingAndApexAgainstTheCommandAndWritesNothing) {
  const fs::path cfg = config_copy("capstep_identify_sweep.yaml", "min_step_size", "0.12");
  const std::string before = read_text(cfg);
  const auto r =
      run_capstep("identify" + kShort + " --step-sizes 0.15,0.16,0.17 --config " + cfg.string());
  ASSERT_EQ(r.status, 0) << r.output;
  // One row per step size with a landing between two soles' width and a maximal step, and an
  // apex inside the landing.
  const std::string num = "([0-9]+\\.[0-9]+)";
  for (const char* s : {"0.1500", "0.1600", "0.1700"}) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m,
                                  std::regex(std::string("\n +") + s + " +" + num + " +" + num)))
        << s << "\n"
        << r.output;
    EXPECT_GT(std::stod(m[1]), 0.08) << s;
    EXPECT_LT(std::stod(m[1]), 0.20) << s;
    EXPECT_GT(std::stod(m[2]), 0.0) << s;
    EXPECT_LT(std::stod(m[2]), std::stod(m[1])) << s;
  }
  // Both fits with finite slopes and standard errors; the LIP's apex slope beside the measured one.
  for (const char* fit : {"landed per commanded step:", "alpha per commanded step:"})
    EXPECT_TRUE(std::regex_search(
        r.output,
        std::regex(std::string(fit) + " +slope [-+][0-9]+\\.[0-9]+ \\+- [0-9]+\\.[0-9]+")))
        << fit << "\n"
        << r.output;
  EXPECT_NE(r.output.find("(the controller's LIP: +0.36)"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(cfg), before);
}

TEST(IdentifyCli, StepSizeSweepRejectsBadSizesBeforeWalking) {
  const auto one = run_capstep("identify --step-sizes 0.16,0.16");
  EXPECT_NE(one.status, 0);
  EXPECT_NE(one.output.find("at least two different step sizes"), std::string::npos) << one.output;
  const auto outside = run_capstep("identify --step-sizes 0.10,0.16");
  EXPECT_NE(outside.status, 0);
  EXPECT_NE(outside.output.find("0.1000 m lies outside [controller.min_step_size"),
            std::string::npos)
      << outside.output;
  EXPECT_EQ(outside.output.find("open-loop stepping"), std::string::npos) << outside.output;
  const auto traced = run_capstep("identify --step-sizes 0.15,0.16 --trace /dev/null");
  EXPECT_NE(traced.status, 0);
  EXPECT_NE(traced.output.find("not with --step-sizes"), std::string::npos) << traced.output;
}

}  // namespace
