// The balance config against the robot at load: every value that does not fit the model is
// refused with the file, the line, the key and the model's limit.
#include "control/balance/balance_model_check.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "tests/control/model/text_edits.hpp"
#include "tests/models/kidsize_paths.hpp"

namespace capstep::control {
namespace {

using test::slurp;

const RobotModel& teensize() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

const std::string kShipped = slurp(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");

// The shipped config with `key: value` (indented, in its section) replaced; its line in `line`.
std::string with(const std::string& key, const std::string& value, int* line) {
  const std::regex re("\n  " + key + ": [^ \n]+");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(kShipped, m, re)) << key;
  *line =
      2 + static_cast<int>(std::count(kShipped.begin(), kShipped.begin() + m.position(0), '\n'));
  return std::regex_replace(kShipped, re, "\n  " + key + ": " + value,
                            std::regex_constants::format_first_only);
}

std::string error_of(const std::string& text, const RobotModel& model) {
  try {
    const BalanceConfig c = parse_balance_config(text, "balance.yaml");
    check_balance_against_model(c, measure_robot_geometry(model), "balance.yaml", text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BalanceModelCheck, TheShippedConfigsFitTheirRobots) {
  EXPECT_EQ(error_of(kShipped, teensize()), "");
  const std::string variant = std::string(CAPSTEP_SOURCE_DIR) + "/config/variants/strong_hips_lip/";
  const RobotModel strong = RobotModel::load(
      std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf", variant + "robot.yaml");
  EXPECT_EQ(error_of(slurp(variant + "balance.yaml"), strong), "");
}

struct Case {
  const char* key;
  const char* value;
  const char* message;  // what and the model's limit
};

TEST(BalanceModelCheck, ValuesBeyondTheModelNameFileLineKeyAndLimit) {
  const Case cases[] = {
      {"leg_height", "0.70",
       "gait.leg_height: 0.7 m is beyond the legs' reach (straight leg: 0.605 m hip to sole)"},
      {"leg_height", "0.10",
       "gait.leg_height: 0.1 m is below the folded leg's hip-to-sole distance"},
      {"hip_width", "0.20",
       "gait.hip_width: 0.2 m differs from the model's hip width (0.160 m); set it to 0.160 m"},
      {"min_step_size", "0.10",
       "controller.min_step_size: 0.1 m is narrower than the feet (0.120 m wide)"},
      {"max_step_size", "0.70",
       "controller.max_step_size: 0.7 m is beyond the legs' lateral reach"},
      {"sway_amplitude", "0.09",
       "gait.sway_amplitude: 0.09 m moves the trunk beyond the stance hip (half the hip width: "
       "0.080 m)"},
      {"step_height", "0.40", "gait.step_height: 0.4 m lifts the swing sole beyond the folded leg"},
  };
  for (const Case& c : cases) {
    int line = 0;
    const std::string text = with(c.key, c.value, &line);
    const std::string e = error_of(text, teensize());
    std::ostringstream where;
    where << "balance.yaml:" << line << ": ";
    EXPECT_EQ(e.rfind(where.str(), 0), 0u) << c.key << ": " << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
}

// The shipped robot's config on the half-size robot: its leg height is beyond that robot's legs.
TEST(BalanceModelCheck, AnotherRobotsConfigIsRefused) {
  const RobotModel kid = RobotModel::load(test::kKidsizeUrdf, test::kKidsizeRobotYaml);
  const std::string e = error_of(kShipped, kid);
  EXPECT_NE(e.find("gait.leg_height: 0.57 m is beyond the legs' reach (straight leg: 0.272 m"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("use the standing pose's hip-to-sole height, 0.258 m"), std::string::npos) << e;
}

}  // namespace
}  // namespace capstep::control
