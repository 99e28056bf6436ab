// Live edits of the actuation config's text: the values listed are the file's live keys, an edit
// replaces exactly one value (flow maps and block lines, comments kept) and the loader reads the
// result back with the new value.
#include "control/actuation/actuation_edit.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "control/actuation/actuation_config.hpp"
#include "control/model/robot_model.hpp"

namespace {

using namespace capstep::control;

std::string shipped() {
  std::ifstream in(std::string(CAPSTEP_SOURCE_DIR) + "/config/actuation.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const RobotModel& model() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

TEST(ActuationEdit, ListsTheTopLevelNumbersAndTheStiffnessScales) {
  const auto v = actuation_live_values(shipped());
  EXPECT_DOUBLE_EQ(v.at("gravity_scale"), 1.0);
  EXPECT_DOUBLE_EQ(v.at("single_support_share"), 0.9);
  EXPECT_DOUBLE_EQ(v.at("servo_models.MX-106-2.0.stance"), 1.0);
  EXPECT_EQ(v.count("servo_models.MX-106-2.0.position_p_gain"), 0U);  // start only
  EXPECT_EQ(v.count("mode"), 0U);
  EXPECT_TRUE(actuation_start_only("servo_models.MX-106-2.0.position_p_gain"));
  EXPECT_FALSE(actuation_start_only("servo_models.MX-106-2.0.stance"));
}

TEST(ActuationEdit, AnEditChangesOneValueAndTheLoaderReadsIt) {
  const std::string text = shipped();
  std::string edited = with_actuation_value(text, "servo_models.MX-64-2.0.stand", "0.4", "a.yaml");
  edited = with_actuation_value(edited, "servo_models.MX-64-2.0.double_support", "0.6", "a.yaml");
  edited = with_actuation_value(edited, "gravity_scale", "0.5", "a.yaml");
  EXPECT_EQ(edited.size(), text.size());  // three "1.0" became "0.4", "0.6", "0.5"
  const auto v = actuation_live_values(edited);
  EXPECT_DOUBLE_EQ(v.at("servo_models.MX-64-2.0.stand"), 0.4);
  EXPECT_DOUBLE_EQ(v.at("servo_models.MX-64-2.0.double_support"), 0.6);
  EXPECT_DOUBLE_EQ(v.at("servo_models.MX-64-2.0.stance"), 1.0);  // "stand" is not "stance"
  EXPECT_DOUBLE_EQ(v.at("servo_models.MX-106-2.0.stand"), 1.0);
  EXPECT_DOUBLE_EQ(v.at("gravity_scale"), 0.5);
  EXPECT_NE(edited.find("gravity_scale: 0.5              # multiplies"), std::string::npos);
  const ActuationConfig c = parse_actuation_config(edited, "a.yaml", model());
  EXPECT_DOUBLE_EQ(c.gravity_scale, 0.5);
}

TEST(ActuationEdit, BlockStyleJointOverridesAndMissingKeys) {
  const std::string text =
      "mode: position_substitution\njoints:\n  j1:\n    stance: 0.3  # x\n"
      "    swing: 0.2\n  j2: {stance: 0.1}\nother: 1\n";
  const std::string e = with_actuation_value(text, "joints.j1.swing", "0.25", "t.yaml");
  EXPECT_NE(e.find("    swing: 0.25\n"), std::string::npos) << e;
  EXPECT_NE(
      with_actuation_value(text, "joints.j2.stance", "0.5", "t.yaml").find("j2: {stance: 0.5}"),
      std::string::npos);
  EXPECT_THROW(with_actuation_value(text, "joints.j3.stance", "0.5", "t.yaml"), std::runtime_error);
  EXPECT_THROW(with_actuation_value(text, "gravity_scale", "0.5", "t.yaml"), std::runtime_error);
}

}  // namespace
