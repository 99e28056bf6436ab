// The field's placement in the simulated world: the start pose maps back, and with the magnetic
// north it picks, the standing robot's attitude estimator reads, through the localization's
// compass mapping, the start heading on the field.
#include "sim/field/field_placement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/localization/compass_heading.hpp"
#include "sim/lockstep_rig.hpp"
#include "tests/sim/robot_fixture.hpp"

namespace capstep::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(FieldPlacement, TheRobotsWorldPoseMapsToTheStartPose) {
  const control::FieldPose robot{0.4, -0.2, 10.0 * kDeg}, start{-1.5, -2.0, 90.0 * kDeg};
  const FieldPlacement p = place_field(robot, start);
  EXPECT_NEAR(p.theta_rad, -80.0 * kDeg, 1e-12);
  const control::FieldPose back = world_to_field(p, robot);
  EXPECT_NEAR(back.x_m, start.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, start.y_m, 1e-12);
  EXPECT_NEAR(back.theta_rad, start.theta_rad, 1e-12);
  // One metre along the robot's forward axis is one metre along the field's +y.
  const control::FieldPose ahead =
      world_to_field(p, {robot.x_m + std::cos(robot.theta_rad),
                         robot.y_m + std::sin(robot.theta_rad), robot.theta_rad});
  EXPECT_NEAR(ahead.x_m, -1.5, 1e-12);
  EXPECT_NEAR(ahead.y_m, -1.0, 1e-12);
}

TEST(FieldPlacement, TheEstimatorsHeadingMapsToTheStartHeadingOnTheField) {
  const control::RobotModel& model = testing::shipped_model();
  control::CompassModel compass;
  compass.field_heading_rad = 30.0 * kDeg;
  compass.declination_rad = 2.0 * kDeg;
  const control::FieldPose start{1.0, 0.5, -120.0 * kDeg};
  // The simulated robot stands up facing the world's +x axis.
  const FieldPlacement p = place_field({0.0, 0.0, 0.0}, start);
  SimConfig cfg = testing::shipped_sim_config();
  cfg.magnetometer.north_heading_rad =
      magnetic_north_for(p, compass, model.config().estimator.declination_rad);
  LockstepRig rig(
      model, control::load_balance_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml"),
      cfg, 3);
  ASSERT_TRUE(rig.run_for(1.5));
  ASSERT_TRUE(rig.cycle().attitude().initialised);
  const double theta =
      control::field_theta_from_compass(compass, rig.cycle().attitude().heading_rad);
  EXPECT_NEAR(control::wrap_angle(theta - start.theta_rad), 0.0, 1.5 * kDeg) << theta / kDeg;
}

}  // namespace
}  // namespace capstep::sim
