// The feet collide with each other (contact.feet_collide): legs swung inward so the feet overlap
// touch at once and are pushed apart; with the option off they pass through each other.
#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "tests/sim/robot_fixture.hpp"

namespace capstep::sim {
namespace {

struct Overlap {
  int foot_foot_points = 0;
  double separation_before = 0.0, separation_after = 0.0;
};

// Hip rolls turned 0.06 rad inward: the soles (0.12 m wide, 0.16 m apart) overlap by ~3 cm.
Overlap run(bool feet_collide) {
  const RobotDescription& robot = testing::shipped_robot();
  SimConfig cfg = testing::shipped_sim_config();
  cfg.contact.feet_collide = feet_collide;
  cfg.physics.gravity_m_s2 = 0.0;  // only the feet act on each other
  World w(robot, cfg.physics, cfg.contact);
  std::vector<double> q(robot.joints.size(), 0.0);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    if (robot.joints[j].name == "left_hip_roll") q[j] = -0.06;
    if (robot.joints[j].name == "right_hip_roll") q[j] = 0.06;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 1.0;  // in the air: no ground contact
  w.place(q.data(), X);
  const auto lf = static_cast<std::size_t>(robot.find_body("left_foot"));
  const auto rf = static_cast<std::size_t>(robot.find_body("right_foot"));
  Overlap o;
  w.step();  // the first step settles the placement (the joints' constraints)
  o.foot_foot_points = w.contacts().foot_foot_points;
  o.separation_before = w.body_com(lf).y() - w.body_com(rf).y();
  for (int i = 0; i < 200; ++i) w.step();
  o.separation_after = w.body_com(lf).y() - w.body_com(rf).y();
  return o;
}

TEST(WorldFeet, OverlappingFeetArePushedApart) {
  const Overlap on = run(true);
  ASSERT_GT(on.separation_before, 0.0);
  ASSERT_LT(on.separation_before, 0.11) << "the pose must overlap the feet";
  EXPECT_GT(on.foot_foot_points, 0);
  EXPECT_GT(on.separation_after, on.separation_before + 0.01);
}

TEST(WorldFeet, WithoutFeetCollisionTheyPassThrough) {
  const Overlap off = run(false);
  EXPECT_EQ(off.foot_foot_points, 0);
  EXPECT_NEAR(off.separation_after, off.separation_before, 0.003);
}

}  // namespace
}  // namespace capstep::sim
