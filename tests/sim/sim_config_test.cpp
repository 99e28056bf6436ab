// Loading config/sim.yaml: the shipped file is valid; typos, wrong types and bad values are
// errors naming the file, line and key.
#include "sim/sim_config.hpp"

#include "sim/simulation.hpp"
#include "tests/sim/robot_fixture.hpp"

#include <gtest/gtest.h>

#include <string>

namespace capstep::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_sim_config(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, ShippedFileLoads) {
  const SimConfig c = testing::shipped_sim_config();
  EXPECT_EQ(c.physics.step_s, 0.001);
  EXPECT_EQ(c.physics.solver, Solver::quickstep);
  ASSERT_EQ(c.servo.model_gains.size(), 2U);
  EXPECT_EQ(c.servo.model_gains[0].first, "MX-106-2.0");
  EXPECT_EQ(c.servo.model_gains[1].first, "XM540-W270");  // the knees
}

TEST(SimConfig, ErrorsNameFileLineAndKey) {
  EXPECT_NE(error_of("physics:\n  step_s: 0.001\n  iteratons: 20\n")
                .find("test.yaml:3: physics.iteratons: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("physics:\n  solver: euler\n").find("test.yaml:2: physics.solver"),
            std::string::npos);
  EXPECT_NE(error_of("contact:\n  friction_mu: lots\n")
                .find("test.yaml:2: contact.friction_mu: "
                      "expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("contact:\n  feet_collide: sometimes\n")
                .find("test.yaml:2: contact.feet_collide: expected true or false"),
            std::string::npos);
  EXPECT_NE(error_of("servo:\n  reflected_inertia: 0.004\n")
                .find("test.yaml:2: servo.reflected_inertia: expected true or false"),
            std::string::npos);
  EXPECT_NE(error_of("physics:\n  step_s: 0.5\n").find("physics.step_s: must be in"),
            std::string::npos);
  EXPECT_NE(error_of("imu:\n  gyro_bias_rad_s: [1, 2]\n").find("expected [x, y, z]"),
            std::string::npos);
  EXPECT_NE(error_of("servo:\n  position_p_gain: 20000\n").find("0..16383"), std::string::npos);
  EXPECT_NE(error_of("seeed: 3\n").find("test.yaml:1: sim.seeed: unknown key"), std::string::npos);
  EXPECT_NE(error_of("physics:\n  constraint_order: sorted\n")
                .find("test.yaml:2: physics.constraint_order: 'sorted': use random or fixed"),
            std::string::npos);
  EXPECT_NE(error_of("physics:\n  iterations: 30\n  iterations: 0\n")
                .find("test.yaml:3: physics.iterations: duplicate key"),
            std::string::npos);
  EXPECT_NE(error_of("seed: 1\nseed: 2\n").find("test.yaml:2: sim.seed: duplicate key"),
            std::string::npos);
  EXPECT_EQ(error_of("physics:\n  iterations: 30\n"), "");
  EXPECT_EQ(error_of("physics:\n  constraint_order: fixed\n"), "");
  EXPECT_EQ(error_of("contact:\nimu: {}\n"), "");  // empty sections keep the defaults
  EXPECT_EQ(error_of(""), "");
}

TEST(SimConfig, UnknownJointOrServoModelIsRejectedAtBuild) {
  SimConfig c = testing::shipped_sim_config();
  c.servo.joint_gains.emplace_back("left_knees", PidGainsTicks{});
  EXPECT_THROW(Simulation(testing::shipped_robot(), c), std::invalid_argument);
  SimConfig d = testing::shipped_sim_config();
  d.servo.model_gains.emplace_back("MX-107-2.0", PidGainsTicks{});
  EXPECT_THROW(Simulation(testing::shipped_robot(), d), std::invalid_argument);
}

}  // namespace
}  // namespace capstep::sim
