// The field from config/field.yaml: the TeenSize landmarks where soccer.md puts them, the field's
// point symmetry, and the loader's errors (file, line, key and fix).
#include "control/world/field_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace capstep::control {
namespace {

std::string shipped_text() {
  std::ifstream in(std::string(CAPSTEP_SOURCE_DIR) + "/config/field.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const std::string& text) {
  try {
    field_model_from_string(text, "config/field.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool has_landmark(const FieldModel& f, LandmarkType t, double x, double y) {
  for (const Landmark& lm : f.landmarks_of(t))
    if (std::abs(lm.position_in_field.x_m - x) < 1e-9 &&
        std::abs(lm.position_in_field.y_m - y) < 1e-9)
      return true;
  return false;
}

TEST(FieldLoader, ShippedTeenSizeFieldHasTheLandmarksOfTheRules) {
  const FieldModel f = load_field_model(std::string(CAPSTEP_SOURCE_DIR) + "/config/field.yaml");
  EXPECT_DOUBLE_EQ(f.dimensions().length_m, 9.0);
  EXPECT_DOUBLE_EQ(f.dimensions().width_m, 6.0);
  EXPECT_EQ(f.landmarks_of(LandmarkType::goal_post).size(), 4u);
  EXPECT_EQ(f.landmarks_of(LandmarkType::l_corner).size(), 8u);
  EXPECT_EQ(f.landmarks_of(LandmarkType::t_junction).size(), 6u);
  EXPECT_EQ(f.landmarks_of(LandmarkType::x_crossing).size(), 2u);
  EXPECT_EQ(f.landmarks_of(LandmarkType::penalty_mark).size(), 2u);
  EXPECT_EQ(f.lines().size(), 11u);
  EXPECT_TRUE(has_landmark(f, LandmarkType::goal_post, 4.5, 1.3));
  EXPECT_TRUE(has_landmark(f, LandmarkType::penalty_mark, -2.4, 0.0));
  EXPECT_TRUE(has_landmark(f, LandmarkType::x_crossing, 0.0, -0.75));
  EXPECT_TRUE(has_landmark(f, LandmarkType::t_junction, 0.0, 3.0));
  EXPECT_TRUE(has_landmark(f, LandmarkType::t_junction, -4.5, 2.5));
  EXPECT_TRUE(has_landmark(f, LandmarkType::l_corner, 3.5, -2.5));
  // The corner at (4.5, 3) opens towards the field: its bisector points to -x, -y.
  for (const Landmark& lm : f.landmarks_of(LandmarkType::l_corner)) {
    if (lm.position_in_field.x_m > 4.4 && lm.position_in_field.y_m > 2.9) {
      EXPECT_NEAR(lm.orientation_in_field_rad, -0.75 * std::numbers::pi, 1e-12);
    }
  }
}

TEST(FieldLoader, EveryLandmarkHasAMirrorTwinTurnedByPi) {
  const FieldModel f = field_model_from_string(shipped_text(), "config/field.yaml");
  for (const Landmark& a : f.landmarks()) {
    bool twin = false;
    for (const Landmark& b : f.landmarks_of(a.type)) {
      const bool at = std::abs(a.position_in_field.x_m + b.position_in_field.x_m) < 1e-9 &&
                      std::abs(a.position_in_field.y_m + b.position_in_field.y_m) < 1e-9;
      const double period = a.symmetry > 0 ? 2.0 * std::numbers::pi / a.symmetry : 1.0;
      const double turn = std::remainder(
          b.orientation_in_field_rad - a.orientation_in_field_rad - std::numbers::pi, period);
      twin = twin || (at && (a.symmetry == 0 || std::abs(turn) < 1e-9));
    }
    EXPECT_TRUE(twin) << landmark_type_name(a.type) << " at " << a.position_in_field.x_m << ", "
                      << a.position_in_field.y_m;
  }
}

TEST(FieldLoader, UnknownKeyNamesFileLineAndKey) {
  const std::string e = error_of(shipped_text() + "goal_colour: yellow\n");
  EXPECT_NE(e.find("config/field.yaml:18: goal_colour: unknown key"), std::string::npos) << e;
}

TEST(FieldLoader, MissingKeyIsNamed) {
  const std::string text =
      std::regex_replace(shipped_text(), std::regex("penalty_mark_distance_m:[^\n]*\n"), "");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("penalty_mark_distance_m: missing key"), std::string::npos) << e;
}

TEST(FieldLoader, BadNumberAndContradictingDimensionsNameTheKeyAndTheFix) {
  std::string e =
      error_of(std::regex_replace(shipped_text(), std::regex("width_m: 6.0"), "width_m: six"));
  EXPECT_NE(e.find("config/field.yaml:7: width_m: expected a number"), std::string::npos) << e;
  e = error_of(std::regex_replace(shipped_text(), std::regex("goal_area_width_m: 5.0"),
                                  "goal_area_width_m: 7.0"));
  EXPECT_NE(e.find("goal_area_width_m: not narrower than the field"), std::string::npos) << e;
  EXPECT_NE(e.find("make goal_area_width_m smaller than width_m"), std::string::npos) << e;
}

}  // namespace
}  // namespace capstep::control
