// The shipped 20-DOF robot in ODE: built from control's model, stands 30 s under position
// control, deterministic per seed, impulse and force pushes change momentum by exactly J, falls
// are detected and reset.
#include "sim/simulation.hpp"

#include "control/kinematics/forward_kinematics.hpp"
#include "sim/stand_run.hpp"
#include "tests/sim/robot_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace capstep::sim {
namespace {

using testing::shipped_model;
using testing::shipped_robot;
using testing::shipped_sim_config;

TEST(Simulation, WorldIsBuiltFromTheRobotModel) {
  const control::RobotModel& model = shipped_model();
  const RobotDescription& robot = shipped_robot();
  ASSERT_EQ(robot.joints.size(), model.dof());
  for (std::size_t j = 0; j < model.dof(); ++j)
    EXPECT_EQ(robot.joints[j].name, model.joint(j).name);
  EXPECT_NEAR(robot.total_mass_kg(), model.total_mass(), 1e-9);
  Simulation sim(robot, shipped_sim_config());
  // Standing pose: every hinge reads its standing angle; the lowest point touches the ground.
  for (std::size_t j = 0; j < model.dof(); ++j) {
    EXPECT_NEAR(sim.world().joint_angle(j), model.standing_pose()[j], 1e-9) << model.joint(j).name;
  }
  int feet = 0;
  for (const auto& b : robot.bodies) feet += b.is_foot ? 1 : 0;
  EXPECT_EQ(feet, 2);
  EXPECT_EQ(robot.imu_body, 0);  // the IMU board sits on the trunk
  // The CoM from ODE's bodies equals the model's (placed) CoM from control's kinematics.
  const auto X = link_poses(robot, robot.standing_q_rad.data(), sim.world().link_pose(0));
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    com += robot.bodies[b].mass_kg * (X[b] * robot.bodies[b].com_in_link);
  }
  EXPECT_LT((com / robot.total_mass_kg() - sim.world().com()).norm(), 1e-12);
  // ... and the CoM control's own kinematics computes for the standing pose, moved to the world.
  control::KinematicsData kin(model);
  forward_kinematics(model, kin, control::standing_pose(model));
  const Eigen::Vector3d com_in_trunk = center_of_mass(model, kin);
  EXPECT_LT((sim.world().link_pose(0) * com_in_trunk - sim.world().com()).norm(), 1e-9);
}

TEST(Simulation, RobotStandsThirtySecondsUnderPositionControl) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  StandOptions opt;
  opt.duration_s = 30.0;
  const StandSummary s = run_stand(sim, opt);
  EXPECT_FALSE(s.fell);
  EXPECT_LT(s.max_tilt_rad, 2.0 * std::numbers::pi / 180.0);
  EXPECT_LT(s.tilt_drift_rad, 0.3 * std::numbers::pi / 180.0);  // 0.1 deg per 10 s
  // Yaw creeps 0.40 deg in 30 s since the servos' reflected rotor inertia weighs the light hip
  // and ankle links (0.01 deg without it; QuickStep's convergence, docs/simulation.md); 0.62 deg
  // since the knees carry two XM540-W270, whose rotor inertia differs from the MX-106's.
  EXPECT_LT(s.yaw_drift_rad, 0.7 * std::numbers::pi / 180.0);
  // The feet stay put: QuickStep's random row order let them creep 1.6-2 mm/s (docs).
  EXPECT_LT(s.com_drift_m, 0.015);
  EXPECT_GE(s.foot_points_end, 6);
  EXPECT_EQ(s.other_points_end, 0);
  // Standing still, the feet carry the robot's weight (ground truth from dJointFeedback; one
  // QuickStep solve at the shipped iterations gets the contact forces within a few per cent).
  const GroundTruth g = sim.ground_truth();
  const double fz = g.contacts.force_on_foot[0].z() + g.contacts.force_on_foot[1].z();
  EXPECT_NEAR(fz, sim.world().total_mass() * 9.81, 0.05 * sim.world().total_mass() * 9.81);
}

/// Every body's pose and velocity, bit for bit.
std::vector<double> world_state(const World& w) {
  std::vector<double> out;
  for (std::size_t b = 0; b < w.body_count(); ++b) {
    const dReal* p = dBodyGetPosition(w.ode_body(b));
    const dReal* q = dBodyGetQuaternion(w.ode_body(b));
    const dReal* v = dBodyGetLinearVel(w.ode_body(b));
    const dReal* a = dBodyGetAngularVel(w.ode_body(b));
    out.insert(out.end(),
               {p[0], p[1], p[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], a[0], a[1], a[2]});
  }
  return out;
}

std::vector<double> run_for(Simulation& sim, std::uint64_t seed, double t, SensorFrame& f) {
  sim.reset(seed);
  sim.push_impulse(Eigen::Vector3d(3.0, -2.0, 0.0));  // something to make the run non-trivial
  sim.advance(t);
  sim.read_sensors(f);
  return world_state(sim.world());
}

void same_seed_same_bits_other_seed_other_noise(ConstraintOrder order) {
  SCOPED_TRACE(to_string(order));
  SimConfig config = shipped_sim_config();
  config.physics.constraint_order = order;
  Simulation a(shipped_robot(), config);
  Simulation b(shipped_robot(), config);
  SensorFrame fa{}, fb{}, fc{};
  const auto sa = run_for(a, 7, 2.0, fa);
  const auto sb = run_for(b, 7, 2.0, fb);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
  EXPECT_EQ(fa.q_rad, fb.q_rad);
  EXPECT_EQ(fa.imu.gyro_in_imu_rad_s, fb.imu.gyro_in_imu_rad_s);
  EXPECT_EQ(fa.imu.acc_in_imu_m_s2, fb.imu.acc_in_imu_m_s2);
  // The same object again (reset, not rebuilt) reproduces the run too.
  const auto sa2 = run_for(a, 7, 2.0, fc);
  EXPECT_EQ(std::memcmp(sa.data(), sa2.data(), sa.size() * sizeof(double)), 0);
  // Another seed: other sensor noise. Standing without feedback, the seed reaches the physics
  // only through QuickStep's row order: another trajectory when it is random, the same one
  // when it is fixed.
  const auto sd = run_for(b, 8, 2.0, fc);
  EXPECT_NE(fa.imu.gyro_in_imu_rad_s, fc.imu.gyro_in_imu_rad_s);
  EXPECT_NE(fa.imu.mag_in_imu, fc.imu.mag_in_imu);
  const bool same_physics = std::memcmp(sa.data(), sd.data(), sa.size() * sizeof(double)) == 0;
  EXPECT_EQ(same_physics, order == ConstraintOrder::fixed);
}

TEST(Simulation, SameSeedGivesBitIdenticalRunsDifferentSeedsDiffer) {
  same_seed_same_bits_other_seed_other_noise(ConstraintOrder::random);
  same_seed_same_bits_other_seed_other_noise(ConstraintOrder::fixed);
}

TEST(Simulation, ImpulseChangesMomentumByExactlyJ) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  sim.advance(0.5);
  const double M = sim.world().total_mass();
  // Standing: the change is exactly J at the instant of the push.
  const Eigen::Vector3d J(12.0, -7.0, 0.0);
  const Eigen::Vector3d p0 = sim.world().linear_momentum();
  sim.push_impulse(J);
  EXPECT_LT((sim.world().linear_momentum() - p0 - J).norm(), 1e-9 * J.norm());
  EXPECT_LT((sim.world().com_velocity() - p0 / M - J / M).norm(), 1e-9);
  // In the air (no contact, gravity only vertical), through the integrator: horizontal momentum
  // changes by J within 1 %, in any horizontal direction.
  for (const double dir : {0.0, 0.8, 2.5, 4.0}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation().z() = 3.0;
    sim.world().place(sim.world().robot().standing_q_rad.data(), X);
    const Eigen::Vector3d Jd = 10.0 * Eigen::Vector3d(std::cos(dir), std::sin(dir), 0.0);
    const Eigen::Vector3d before = sim.world().linear_momentum();
    sim.push_impulse(Jd);
    for (int k = 0; k < 50; ++k) sim.step();
    const Eigen::Vector3d dp = sim.world().linear_momentum() - before;
    EXPECT_LT((dp.head<2>() - Jd.head<2>()).norm(), 0.01 * Jd.norm()) << dir;
    EXPECT_EQ(sim.world().contacts().foot_points + sim.world().contacts().other_points, 0);
  }
}

TEST(Simulation, ForcePushOverADurationGivesImpulseFTimesT) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 3.0;
  sim.world().place(sim.world().robot().standing_q_rad.data(), X);
  const Eigen::Vector3d before = sim.world().linear_momentum();
  sim.push_force(Eigen::Vector3d(0.0, 40.0, 0.0), 0.1);
  for (int k = 0; k < 200; ++k) sim.step();
  const Eigen::Vector3d dp = sim.world().linear_momentum() - before;
  EXPECT_NEAR(dp.y(), 4.0, 0.01 * 4.0);
  EXPECT_NEAR(dp.x(), 0.0, 0.01 * 4.0);
}

TEST(Simulation, StrongPushIsDetectedAsAFallAndResetStandsAgain) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  sim.advance(0.3);
  sim.push_impulse(Eigen::Vector3d(40.0, 0.0, 0.0));  // 3 m/s at the CoM: no way to stand
  double t_fall = -1.0;
  for (int k = 0; k < 3000 && t_fall < 0.0; ++k) {
    sim.step();
    if (sim.fall() != FallReason::none) t_fall = sim.time_s();
  }
  EXPECT_GT(t_fall, 0.0);
  const GroundTruth g = sim.ground_truth();
  EXPECT_NE(g.fall, FallReason::none);
  sim.reset_to_standing();
  EXPECT_EQ(sim.fall(), FallReason::none);
  sim.advance(1.0);
  EXPECT_EQ(sim.fall(), FallReason::none);
  EXPECT_LT(sim.ground_truth().trunk_tilt_rad, 2.0 * std::numbers::pi / 180.0);
}

// A robot whose bodies have no collision shapes (the model loader refuses such feet; a
// description built another way may still have none) sinks through the floor: a fall.
TEST(Simulation, ARobotWithoutCollisionShapesSinksAndThatIsAFall) {
  RobotDescription robot = shipped_robot();
  for (auto& b : robot.bodies) b.shapes.clear();
  Simulation sim(robot, shipped_sim_config());
  for (int k = 0; k < 4000 && sim.fall() == FallReason::none; ++k) sim.step();
  EXPECT_EQ(sim.fall(), FallReason::sank);
  EXPECT_STREQ(to_string(sim.fall()), "trunk sank below half its standing height");
}

}  // namespace
}  // namespace capstep::sim
