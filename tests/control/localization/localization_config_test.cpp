// config/localization.yaml loads into the parameters the filter uses (degrees turned into
// radians); its errors name the file, the line, the key and the fix.
#include "control/localization/localization_config.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <regex>

#include "tests/control/localization/config_text.hpp"

namespace capstep::control {
namespace {

std::string shipped_text() { return test::shipped_config_text("localization.yaml"); }

std::string error_of(const std::string& text) {
  return test::load_error(localization_config_from_string, text, "config/localization.yaml");
}

TEST(LocalizationConfig, ShippedConfigLoads) {
  const LocalizationConfig c = localization_config_from_string(shipped_text(), "x.yaml");
  EXPECT_EQ(c.particles, 1000);
  EXPECT_EQ(c.association, Association::sampled);
  EXPECT_TRUE(c.compass.use);
  EXPECT_NEAR(c.compass.sigma_rad, 25.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_GT(c.observations[static_cast<int>(LandmarkType::l_corner)].sigma_orientation_rad, 0.0);
  EXPECT_DOUBLE_EQ(c.motion.gain[1][1], 0.2);
}

TEST(LocalizationConfig, ErrorsNameTheKeyAndTheFix) {
  std::string e = error_of(std::regex_replace(shipped_text(), std::regex("association: sampled"),
                                              "association: nearest"));
  EXPECT_NE(e.find("config/localization.yaml:5: association: unknown association 'nearest'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("write sampled or max_likelihood"), std::string::npos) << e;
  e = error_of(std::regex_replace(shipped_text(), std::regex("gain_y: \\[0.05, 0.2, 0.02\\]"),
                                  "gain_y: [0.05, 0.2]"));
  EXPECT_NE(e.find("motion.gain_y: expected three numbers"), std::string::npos) << e;
  e = error_of(std::regex_replace(shipped_text(), std::regex("goal_post:    \\{"),
                                  "goal_post:    {sigma_orientation_deg: 5, "));
  EXPECT_NE(e.find("observations.goal_post.sigma_orientation_deg: unknown key"), std::string::npos)
      << e;
  e = error_of(
      std::regex_replace(shipped_text(), std::regex("alpha_fast: 0.2"), "alpha_fast: 0.001"));
  EXPECT_NE(e.find("recovery.alpha_fast: slower than alpha_slow"), std::string::npos) << e;
  e = error_of(
      std::regex_replace(shipped_text(), std::regex("particles: 1000"), "particles: 12.5"));
  EXPECT_NE(e.find("particles: not a whole number"), std::string::npos) << e;
}

}  // namespace
}  // namespace capstep::control
