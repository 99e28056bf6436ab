#include "control/balance/balance_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace capstep::control {
namespace {

const std::string kRepoConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml";

std::string repo_text() {
  std::ifstream in(kRepoConfig);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = repo_text();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// The repository config with the line starting with `prefix` replaced by `line`.
std::string with_line(const std::string& prefix, const std::string& line) {
  std::string text = repo_text();
  const auto at = text.find("\n" + prefix) + 1;
  EXPECT_GT(at, 0u) << prefix;
  return text.replace(at, text.find('\n', at) - at, line);
}

void expect_error(const std::string& text, const std::string& needle) {
  try {
    parse_balance_config(text, "test.yaml");
    ADD_FAILURE() << "accepted, expected " << needle;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("test.yaml:", 0), 0u) << e.what();
  }
}

TEST(BalanceConfig, RepositoryConfigLoadsAndIsConsistent) {
  const BalanceConfig c = load_balance_config(kRepoConfig);
  EXPECT_EQ(c.mode, BalanceMode::timing_step_learning);
  EXPECT_EQ(validate(c.controller), "");
  EXPECT_DOUBLE_EQ(c.learner.eta, 0.2);
  // The paper's controller and learner: a point foot, every state of the step learned.
  EXPECT_EQ(c.controller.zmp_limit, 0.0);
  EXPECT_EQ(c.learner.record_from_phase, 0.0);
  // The open-loop step time matches the LIP's nominal step 2 tau (within a cycle or so).
  EXPECT_NEAR(c.controller.open_loop_step_time, 2 * nominal_half_step_time(c.controller), 0.01);
  // The learner's velocity range covers the nominal exchange speed plus a 9 N*s push on 13.5 kg.
  const double v_nom = c.controller.omega * std::sqrt(c.controller.delta * c.controller.delta -
                                                      c.controller.alpha * c.controller.alpha);
  EXPECT_GE(c.learner.ydot_max, v_nom + 9.0 / 13.5);
  EXPECT_LE(c.learner.ydot_min, -(v_nom + 9.0 / 13.5));
  EXPECT_GE(c.learner.y_max, c.controller.max_step_size);
}

TEST(BalanceConfig, ErrorsNameLineKeyAndFix) {
  expect_error(replaced("mode: timing_step_learning", "mode: fast"), "mode: 'fast' is not one of");
  expect_error(replaced("record_from_phase: 0.0", "record_from_phase: 1.5"), "record_from_phase");
  expect_error(replaced("zmp_limit: 0.0", "zmp_limit: 0.1"), "zmp_limit");
  expect_error(replaced("  eta: 0.2", "  eta: 0.2\n  etaa: 1"), "learner.etaa: unknown key");
  expect_error(with_line("  omega:", "  omega: fast"), "controller.omega: expected a number");
  expect_error(replaced("  hip_width: 0.16", ""), "gait.hip_width: missing");
  // A repeated key is refused, even when the repeat is the bad value the first would hide.
  expect_error(replaced("  omega: 3.96 ", "  omega: 3.96\n  omega: -5 "), "controller.omega: duplicate key");
  expect_error(replaced("  omega: 3.96 ", "  omega: 1e308 "),
               "omega = 1e+308 must be in (0, 20] 1/s");
  expect_error(replaced("  max_step_time: 1.0 ", "  max_step_time: 1e9 "),
               "max_step_time = 1e+09 must be in (0, 10] s");
  expect_error(replaced("single_support: sway", "single_support: rigid"),
               "gait.single_support: 'rigid' is not sway or hold");
  expect_error(replaced("sway_profile: sine", "sway_profile: cosine"),
               "gait.sway_profile: 'cosine' is not sine or lip");
  {
    std::string text = repo_text();
    const auto at = text.find("\n  delta:") + 1;
    text.replace(at, text.find('\n', at) - at, "  delta: 0.001");
    expect_error(text, "delta = 0.001 must exceed alpha");
  }
  expect_error(replaced("  update_mode: per_cell", "  update_mode: often"), "not per_cell");
  expect_error("mode: [", "YAML syntax error");
  // Line numbers are 1-based and point at the offending key.
  try {
    parse_balance_config(with_line("  omega:", "  omega: fast"), "test.yaml");
  } catch (const std::runtime_error& e) {
    std::istringstream lines(repo_text());
    std::string line;
    int n = 0, omega_line = 0;
    while (std::getline(lines, line)) {
      ++n;
      if (line.rfind("  omega:", 0) == 0) omega_line = n;
    }
    EXPECT_NE(std::string(e.what()).find("test.yaml:" + std::to_string(omega_line) + ":"),
              std::string::npos)
        << e.what();
  }
}

TEST(BalanceConfig, WriteAlphaDeltaKeepsEverythingElse) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_balance_config_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "balance.yaml").string();
  std::filesystem::copy_file(kRepoConfig, path, std::filesystem::copy_options::overwrite_existing);
  write_alpha_delta(path, 0.0512, 0.0734);
  const BalanceConfig c = load_balance_config(path);
  EXPECT_DOUBLE_EQ(c.controller.alpha, 0.0512);
  EXPECT_DOUBLE_EQ(c.controller.delta, 0.0734);
  const BalanceConfig orig = load_balance_config(kRepoConfig);
  EXPECT_DOUBLE_EQ(c.controller.omega, orig.controller.omega);
  EXPECT_EQ(c.learner_table, orig.learner_table);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("alpha: 0.0512"), std::string::npos);
  EXPECT_NE(ss.str().find("# m; nominal step"), std::string::npos) << "comment kept";
  // Refuses values that would not load back, and leaves the file unchanged.
  EXPECT_THROW(write_alpha_delta(path, 0.08, 0.07), std::runtime_error);
  EXPECT_DOUBLE_EQ(load_balance_config(path).controller.alpha, 0.0512);
  std::filesystem::remove_all(dir);
}

TEST(BalanceConfig, IdentifiedCReplacesTheGravityPendulum) {
  const BalanceConfig plain = parse_balance_config(repo_text(), "balance.yaml");
  EXPECT_EQ(plain.controller.identified_c, 0.0);
  EXPECT_DOUBLE_EQ(plain.controller.omega, plain.controller.omega_gravity);
  const BalanceConfig fitted =
      parse_balance_config(with_line("  identified_c:", "  identified_c: 12.25"), "balance.yaml");
  EXPECT_DOUBLE_EQ(fitted.controller.omega, 3.5);
  EXPECT_DOUBLE_EQ(fitted.controller.omega_gravity, plain.controller.omega_gravity);
  // The lip sway is the gait's design and keeps the model's pendulum: identifying must not
  // change the gait it identified.
  EXPECT_DOUBLE_EQ(fitted.gait.lip_omega, plain.controller.omega_gravity);
  expect_error(with_line("  identified_c:", "  identified_c: -3"), "controller.identified_c");
  // A pivot belongs to a fitted pendulum, and must leave an orbit about it.
  expect_error(with_line("  identified_pivot:", "  identified_pivot: -0.05"),
               "controller.identified_pivot");
  std::string both = with_line("  identified_c:", "  identified_c: 12.25");
  both.replace(both.find("  identified_pivot: 0.0"), 23, "  identified_pivot: 0.07");
  expect_error(both, "about the identified pivot");
}

TEST(BalanceConfig, WriteIdentifiedWritesCBesideAlphaAndDelta) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_balance_config_c_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "balance.yaml").string();
  std::filesystem::copy_file(kRepoConfig, path, std::filesystem::copy_options::overwrite_existing);
  write_identified(path, 0.0512, 0.0734, 13.7, -0.021);
  const BalanceConfig c = load_balance_config(path);
  EXPECT_DOUBLE_EQ(c.controller.alpha, 0.0512);
  EXPECT_DOUBLE_EQ(c.controller.identified_c, 13.7);
  EXPECT_DOUBLE_EQ(c.controller.identified_pivot, -0.021);
  EXPECT_NEAR(c.controller.omega, std::sqrt(13.7), 1e-12);
  write_identified(path, 0.0512, 0.0734, 0.0, -0.021);  // no pendulum fitted: sqrt(g/h), sole
  EXPECT_DOUBLE_EQ(load_balance_config(path).controller.identified_pivot, 0.0);
  EXPECT_DOUBLE_EQ(load_balance_config(path).controller.omega,
                   load_balance_config(path).controller.omega_gravity);
  std::filesystem::remove_all(dir);
}

TEST(BalanceConfig, WithBalanceValueReplacesOneKeyOfOneSectionKeepingItsComment) {
  const std::string text =
      with_balance_value(repo_text(), "gait", "step_height", "0.04", "balance.yaml");
  EXPECT_NE(text.find("  step_height: 0.04 "), std::string::npos);
  EXPECT_NE(text.find("# m, swing foot lift"), std::string::npos);
  EXPECT_DOUBLE_EQ(parse_balance_config(text, "edited").gait.step_height, 0.04);
  // max_step_time is a key of both controller and gait: only the section's line changes.
  const BalanceConfig c = parse_balance_config(
      with_balance_value(repo_text(), "gait", "max_step_time", "0.7", "b"), "edited");
  EXPECT_DOUBLE_EQ(c.gait.max_step_time, 0.7);
  EXPECT_DOUBLE_EQ(c.controller.max_step_time,
                   parse_balance_config(repo_text(), "repo").controller.max_step_time);
  try {
    with_balance_value(repo_text(), "gait", "no_such_key", "1", "balance.yaml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("balance.yaml: gait.no_such_key: no such line"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace capstep::control
