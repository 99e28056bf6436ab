// config/localization_run.yaml loads (degrees turned into radians); its errors name the file, the
// line, the key and the fix.
#include "control/localization/localization_run_config.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <regex>

#include "tests/control/localization/config_text.hpp"

namespace capstep::control {
namespace {

std::string shipped_text() { return test::shipped_config_text("localization_run.yaml"); }

std::string error_of(const std::string& text) {
  return test::load_error(localization_run_config_from_string, text,
                          "config/localization_run.yaml");
}

std::string edited(const char* from, const char* to) {
  return std::regex_replace(shipped_text(), std::regex(from), to);
}

TEST(LocalizationRunConfig, ShippedConfigLoads) {
  const LocalizationRunConfig c = localization_run_config_from_string(shipped_text(), "x.yaml");
  EXPECT_TRUE(c.in_simulation);
  EXPECT_TRUE(c.on_robot);
  EXPECT_DOUBLE_EQ(c.rate_hz, 10.0);
  EXPECT_EQ(c.ring_capacity, 16u);
  EXPECT_DOUBLE_EQ(c.start_pose.x_m, -1.5);
  EXPECT_DOUBLE_EQ(c.start_pose.y_m, -2.0);
  EXPECT_NEAR(c.start_pose.theta_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(c.start_sigma_theta_rad, 15.0 * std::numbers::pi / 180.0, 1e-12);
}

TEST(LocalizationRunConfig, ErrorsNameTheKeyAndTheFix) {
  std::string e = error_of(edited("ring_capacity: 16", "ring_capacity: 12"));
  EXPECT_NE(e.find("config/localization_run.yaml:8: ring_capacity: not a power of two"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("write a power of two"), std::string::npos) << e;
  e = error_of(edited("  theta_deg: 90.0\n", ""));
  EXPECT_NE(e.find("start_pose"), std::string::npos) << e;
  EXPECT_NE(e.find("theta_deg"), std::string::npos) << e;
  e = error_of(edited("rate_hz: 10.0", "rate_hz: 0"));
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << e;
  e = error_of(edited("on_robot: true", "on_robot: maybe"));
  EXPECT_NE(e.find("on_robot"), std::string::npos) << e;
  e = error_of(edited("seed: 7", "seed: 7\nseeds: 8"));
  EXPECT_NE(e.find("seeds: unknown key"), std::string::npos) << e;
}

}  // namespace
}  // namespace capstep::control
