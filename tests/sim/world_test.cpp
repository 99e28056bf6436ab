// The ODE world against closed forms: free fall, a physical pendulum (exact elliptic period),
// inertia rotation, hinge zero pose and sign, motor damping, resting contact forces.
#include "sim/world.hpp"

#include "tests/sim/test_robots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capstep::sim {
namespace {

using testing::box_body;
using testing::pendulum_rig;
using testing::single_box;

PhysicsConfig physics(Solver s = Solver::dworldstep) {
  PhysicsConfig p;
  p.solver = s;
  return p;
}

TEST(World, FreeFallMatchesClosedForm) {
  World w(single_box(2.0, {0.1, 0.2, 0.3}, false), physics(), ContactConfig{});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 10.0);
  w.place(nullptr, X);
  const int n = 1000;
  for (int i = 0; i < n; ++i) w.step();
  const double t = n * w.step_s(), g = 9.81, h = w.step_s();
  // Semi-implicit Euler: v exact, z = z0 - g h^2 n(n+1)/2, within g*h*t/2 of the continuous form.
  EXPECT_NEAR(w.body_com_velocity(0).z(), -g * t, 1e-9);
  EXPECT_NEAR(w.body_com(0).z(), 10.0 - g * h * h * n * (n + 1) / 2.0, 1e-9);
  EXPECT_NEAR(w.body_com(0).z(), 10.0 - 0.5 * g * t * t, 0.5 * g * h * t + 1e-9);
  EXPECT_NEAR(w.body_com(0).x(), 0.0, 1e-12);
}

/// Complete elliptic integral of the first kind K(k) via the arithmetic-geometric mean.
double elliptic_k(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 30; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return std::numbers::pi / (2.0 * a);
}

/// Period from successive upward zero crossings of q (linear interpolation).
double measure_period(World& w, double q0, int steps) {
  std::vector<double> crossings;
  double prev = q0;
  for (int i = 0; i < steps; ++i) {
    w.step();
    const double q = w.joint_angle(0);
    if (prev < 0.0 && q >= 0.0) {
      crossings.push_back(w.time_s() - w.step_s() * q / (q - prev));
    }
    prev = q;
  }
  EXPECT_GE(crossings.size(), 3U);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(World, PendulumPeriodMatchesEllipticClosedForm) {
  const double m = 1.5, l = 0.4, rg = 0.05, g = 9.81;
  const double I_pivot = m * (rg * rg + l * l);
  for (const double q0 : {0.05, 1.0}) {
    for (const Solver s : {Solver::dworldstep, Solver::quickstep}) {
      World w(pendulum_rig(m, l, rg), physics(s), ContactConfig{});
      const double q[1] = {q0};
      w.place(q, Eigen::Isometry3d::Identity());
      ASSERT_NEAR(w.joint_angle(0), q0, 1e-12);
      const double T = 4.0 * std::sqrt(I_pivot / (m * g * l)) * elliptic_k(std::sin(q0 / 2.0));
      const double T_meas = measure_period(w, q0, 5000);
      EXPECT_NEAR(T_meas, T, 2e-3 * T) << "q0 " << q0 << " solver " << to_string(s);
    }
  }
}

// A servo's reflected rotor inertia turns with its joint: the pendulum swings as if its inertia
// about the pivot were I + J (and the hinge axis may point anywhere in the link frame).
TEST(World, ReflectedRotorInertiaAddsToTheLinkAboutTheHinge) {
  const double m = 0.3, l = 0.05, rg = 0.03, g = 9.81, J = 4e-3, q0 = 0.05;
  const double I_pivot = m * (rg * rg + l * l);
  RobotDescription r = pendulum_rig(m, l, rg);
  r.joints[0].servo.reflected_inertia_kg_m2 = J;
  World w(r, physics(), ContactConfig{});
  const double q[1] = {q0};
  w.place(q, Eigen::Isometry3d::Identity());
  const double T = 4.0 * std::sqrt((I_pivot + J) / (m * g * l)) * elliptic_k(std::sin(q0 / 2.0));
  EXPECT_NEAR(measure_period(w, q0, 12000), T, 2e-3 * T);
  // Without it the same link swings 2.2 times faster.
  World bare(pendulum_rig(m, l, rg), physics(), ContactConfig{});
  bare.place(q, Eigen::Isometry3d::Identity());
  const double T_bare = 4.0 * std::sqrt(I_pivot / (m * g * l)) * elliptic_k(std::sin(q0 / 2.0));
  EXPECT_NEAR(measure_period(bare, q0, 12000), T_bare, 2e-3 * T_bare);
  EXPECT_GT(T / T_bare, 2.1);
}

TEST(World, InertiaIsRotatedIntoTheWorld) {
  RobotDescription r = single_box(1.0, {0.1, 0.2, 0.4}, false);
  r.bodies[0].inertia_about_com_in_link(0, 1) = r.bodies[0].inertia_about_com_in_link(1, 0) = 1e-3;
  PhysicsConfig p = physics();
  p.gravity_m_s2 = 0.0;
  World w(r, p, ContactConfig{});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  w.place(nullptr, X);
  const Eigen::Vector3d tau(0.3, -0.2, 0.5);
  dBodyAddTorque(w.ode_body(0), tau.x(), tau.y(), tau.z());
  w.step();
  const Eigen::Matrix3d I_world =
      X.linear() * r.bodies[0].inertia_about_com_in_link * X.linear().transpose();
  const Eigen::Vector3d expected = w.step_s() * I_world.inverse() * tau;
  EXPECT_LT((w.body_angular_velocity(0) - expected).norm(), 1e-9 * expected.norm() + 1e-12);
}

TEST(World, HingeAnglesReadTheUrdfAnglesAfterPlacement) {
  const RobotDescription r = testing::planar_biped();
  World w(r, physics(), ContactConfig{});
  const double q[4] = {0.3, -0.2, -0.1, 0.25};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  w.place(q, X);
  for (std::size_t j = 0; j < 4; ++j) EXPECT_NEAR(w.joint_angle(j), q[j], 1e-12) << j;
  // Link poses come back from the bodies as the kinematics put them.
  const auto X_links = link_poses(r, q, X);
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    EXPECT_TRUE(w.link_pose(b).isApprox(X_links[b], 1e-12)) << b;
  }
}

TEST(World, MotorCfmGivesTheRequestedDamping) {
  PhysicsConfig p = physics();
  p.gravity_m_s2 = 0.0;
  World w(pendulum_rig(1.0, 0.2, 0.05), p, ContactConfig{});
  w.place(nullptr, Eigen::Isometry3d::Identity());
  const double b = 2.0, tau_ext = 0.5;
  for (int i = 0; i < 3000; ++i) {
    w.set_motor(0, 0.0, 100.0, w.motor_cfm_for_damping(b));
    // A hinge torque on the link (the base is welded): steady rate -> tau_ext / b.
    w.add_torque(0, tau_ext);
    w.step();
  }
  EXPECT_NEAR(w.joint_rate(0), tau_ext / b, 1e-3 * tau_ext / b);
}

TEST(World, BoxRestsOnFourSoftContactsCarryingItsWeight) {
  RobotDescription r = single_box(3.0, {0.2, 0.1, 0.05}, true);
  r.bodies[0].is_foot = true;
  World w(r, physics(Solver::quickstep), ContactConfig{});
  w.place_on_ground(nullptr);
  for (int i = 0; i < 2000; ++i) w.step();
  EXPECT_EQ(w.contacts().points_per_foot[0], 4);
  EXPECT_EQ(w.contacts().other_points, 0);
  EXPECT_NEAR(w.contacts().force_on_foot[0].z(), 3.0 * 9.81, 0.01 * 3.0 * 9.81);
  EXPECT_NEAR(w.contacts().force_on_foot[0].head<2>().norm(), 0.0, 1e-6);
  // Rests in the surface layer plus the spring's static deflection mg/(4 kp).
  const double depth = -(w.body_com(0).z() - 0.025);
  EXPECT_GT(depth, 0.0);
  EXPECT_LT(depth, 0.001 + 3.0 * 9.81 / (4 * 1e5) + 1e-4);
  EXPECT_LT(w.body_com_velocity(0).norm(), 1e-4);
}


TEST(World, EveryShapeReachingTheGroundTouchesItWhateverItsOffsetAndTilt) {
  // The world skips the plane test for geoms whose bounding sphere is above the ground: a shape
  // whose lowest point dips 0.2 mm below z = 0 must still make contact, at +0.2 mm it must not,
  // for every primitive, off the body origin and tilted.
  const Eigen::Vector3d sizes[] = {{0.2, 0.1, 0.05}, {0.04, 0, 0}, {0.03, 0.2, 0}, {0.05, 0.1, 0}};
  const CollisionShape::Type types[] = {CollisionShape::Type::box, CollisionShape::Type::sphere,
                                        CollisionShape::Type::capsule,
                                        CollisionShape::Type::cylinder};
  for (int k = 0; k < 4; ++k) {
    RobotDescription r = single_box(1.0, {0.1, 0.1, 0.1}, false);
    CollisionShape shape;
    shape.type = types[k];
    shape.size = sizes[k];
    shape.X_link_shape.translation() = Eigen::Vector3d(0.05, -0.1, -0.3);
    shape.X_link_shape.linear() =
        Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
    r.bodies[0].shapes.push_back(shape);
    World w(r, physics(Solver::quickstep), ContactConfig{});
    for (const double gap : {-2e-4, 2e-4}) {
      w.place_on_ground(nullptr);  // lowest point at z = 0 (upright root)
      Eigen::Isometry3d X = w.link_pose(0);
      X.translation().z() += gap;
      w.place(nullptr, X);
      w.step();
      if (gap < 0) {
        EXPECT_GT(w.contacts().other_points, 0) << "shape " << k;
      } else {
        EXPECT_EQ(w.contacts().other_points, 0) << "shape " << k;
      }
    }
  }
}

}  // namespace
}  // namespace capstep::sim
