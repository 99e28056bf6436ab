// The parameter server without its socket: an accepted value reaches the loop's mailbox as a
// complete parameter set and the logger's ring as a change; a refused one touches neither.
#include "tools/telemetry/param_server.hpp"

#include <gtest/gtest.h>

#include <string>

#include "control/model/robot_model.hpp"

namespace {

using namespace capstep;
using namespace capstep::telemetry;

const std::string kBalance = std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml";

TEST(ParamServer, AnAcceptedValueReachesTheLoopAndTheLogger) {
  rt::Mailbox<LiveBalanceParams> to_loop;
  rt::SpscRing<ParamChange> to_logger(8);
  ParamServer server(kBalance, to_loop, to_logger);
  EXPECT_EQ(server.handle("set gait.step_height 0.04").rfind("ok gait.step_height = 0.04", 0), 0U);
  LiveBalanceParams p;
  ASSERT_EQ(to_loop.read(p), 1U);
  EXPECT_DOUBLE_EQ(p.gait.step_height, 0.04);
  EXPECT_GT(p.controller.alpha, 0.0);  // the rest of the set as loaded
  ParamChange c;
  ASSERT_TRUE(to_logger.try_pop(c));
  EXPECT_STREQ(c.name.data(), "gait.step_height");
  EXPECT_DOUBLE_EQ(c.new_value, 0.04);
  EXPECT_EQ(server.handle("get gait.step_height"), "ok gait.step_height 0.04\n");
}

TEST(ParamServer, ARefusedValueChangesNothing) {
  rt::Mailbox<LiveBalanceParams> to_loop;
  rt::SpscRing<ParamChange> to_logger(8);
  ParamServer server(kBalance, to_loop, to_logger);
  const std::string before = server.handle("get controller.min_step_size");
  // Above max_step_size: the controller's own validation refuses it.
  const std::string r = server.handle("set controller.min_step_size 0.5");
  EXPECT_EQ(r.rfind("error: controller.min_step_size = 0.5 rejected", 0), 0U) << r;
  EXPECT_EQ(to_loop.version(), 0U);
  ParamChange c;
  EXPECT_FALSE(to_logger.try_pop(c));
  EXPECT_EQ(server.handle("get controller.min_step_size"), before);
  EXPECT_EQ(server.handle("set no.such 1").rfind("error: no.such: no such live parameter", 0), 0U);
  EXPECT_EQ(server.handle("bogus").rfind("error:", 0), 0U);
}

TEST(ParamServer, ActuationScalesAreLiveAndItsServoConstantsAreNot) {
  const std::string src = CAPSTEP_SOURCE_DIR;
  const auto model =
      control::RobotModel::load(src + "/models/teensize.urdf", src + "/config/robot.yaml");
  rt::Mailbox<LiveBalanceParams> to_loop;
  rt::SpscRing<ParamChange> to_logger(8);
  ParamServer server(kBalance, model, src + "/config/actuation.yaml", to_loop, to_logger);
  const std::string key = "actuation.servo_models.MX-106-2.0.double_support";
  const std::string r = server.handle("set " + key + " 0.7");
  EXPECT_EQ(r.rfind("ok " + key + " = 0.7 (was 1)", 0), 0U) << r;
  LiveBalanceParams p;
  ASSERT_EQ(to_loop.read(p), 1U);
  ASSERT_TRUE(p.has_actuation);
  int scaled = 0;  // the joints driven by that servo model
  for (std::size_t j = 0; j < model.dof(); ++j) {
    if (model.joint(j).servo.model != control::ServoModel::mx106_2) continue;
    EXPECT_DOUBLE_EQ(p.actuation.joints[j].stiffness[3], 0.7);
    ++scaled;
  }
  EXPECT_GT(scaled, 0);
  EXPECT_DOUBLE_EQ(p.controller.alpha, 0.058);  // the balance part as loaded
  ParamChange c;
  ASSERT_TRUE(to_logger.try_pop(c));
  EXPECT_STREQ(c.name.data(), key.c_str());
  // Out of [0, 1]: the actuation loader refuses it; the servo constants are start-only.
  const std::string high = server.handle("set " + key + " 1.5");
  EXPECT_EQ(high.rfind("error: " + key + " = 1.5 rejected", 0), 0U) << high;
  const std::string gain =
      server.handle("set actuation.servo_models.MX-106-2.0.position_p_gain 100");
  EXPECT_NE(gain.find("read at start only"), std::string::npos) << gain;
  EXPECT_EQ(to_loop.version(), 1U);
}

}  // namespace
